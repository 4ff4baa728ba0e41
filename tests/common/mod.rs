//! Shared test configuration.
use proptest::test_runner::{Config, RngSeed};

/// Property-test configuration: `cases` cases, no regression file, and a fixed seed so that CI is
/// deterministic; `PROPTEST_RNG_SEED=<n>` explores other cases.
pub fn proptest_config(cases: u32) -> Config {
    let seed = std::env::var("PROPTEST_RNG_SEED").ok().and_then(|v| v.parse().ok()).unwrap_or(20261213);
    Config { failure_persistence: None, rng_seed: RngSeed::Fixed(seed), ..Config::with_cases(cases) }
}
