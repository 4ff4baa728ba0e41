//! Scene files: a TOML description of one computation (molecule, conditions, model, sweep of added turns,
//! solver), the built-in scenes, and `--set KEY=VALUE` overrides.
//!
//! ```toml
//! name = "fig5a"
//! [dna]
//! length_nm = 1430.0
//! bend_modulus_pn_nm2 = 175.0
//! twist_modulus_pn_nm2 = 411.0
//! [conditions]
//! force_pn = 3.0
//! salt_molar = 0.14
//! temperature_k = 298.15
//! [model]
//! construction = "coexistence"      # "coexistence" | "glued" | "straight" | "marko2007"
//! terms = ["tails", "entropy", "electrostatics", "end_loop"]
//! entropy_coefficient = 1.0
//! plectoneme_twist_nm = 24.0
//! [sweep]
//! turns_from = 0.0
//! turns_to = 40.0
//! turns_step = 0.25
//! [solver]
//! method = "sqp"
//! tolerance = 1e-11
//! max_iterations = 200
//! ```
//!
//! Every key is optional; a missing key takes the value shown above (the paper's Fig. 5a scene, which is
//! also [`Dna::default`] and [`Conditions::default`]). Unknown keys are rejected, with the key's dotted name
//! and its line. Values are validated by [`Scene::build`] (the library's [`ParameterError`], with the
//! field's dotted name) and the sweep by [`Sweep::turns`]. The reference of every key is `docs/cli.md`.
//!
//! Overrides ([`apply_override`]) act on the parsed TOML document before it is deserialized, so an
//! overridden key is checked exactly like one in the file: [`load`] does both.
use crate::constructions::{Construction, GluedClosure};
use crate::error::ParameterError;
use crate::model::{Model, Terms, OPTIONAL_TERMS};
use crate::numerics::SqpOptions;
use crate::params::{Conditions, Dna};
use crate::solve::{Setup, StartPolicy};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use thiserror::Error;

/// The built-in scenes: (name, TOML text). `default` is what the command line runs without arguments.
pub const BUILTIN: &[(&str, &str)] = &[
    ("default", include_str!("../scenes/default.toml")),
    ("fig2", include_str!("../scenes/fig2.toml")),
    ("fig3", include_str!("../scenes/fig3.toml")),
    ("fig4", include_str!("../scenes/fig4.toml")),
    ("fig5a", include_str!("../scenes/fig5a.toml")),
    ("fig4_forces", include_str!("../scenes/fig4_forces.toml")),
    ("fig5a_lengths", include_str!("../scenes/fig5a_lengths.toml")),
];

/// The TOML text of a built-in scene, by name.
pub fn builtin(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// Most turn values a sweep may have.
pub const MAX_POINTS: usize = 100_000;

/// Every key a scene file may have: (section, keys). The top-level section is `""`.
pub const KEYS: &[(&str, &[&str])] = &[
    ("", &["name", "dna", "conditions", "model", "sweep", "solver", "family"]),
    ("dna", &["length_nm", "bend_modulus_pn_nm2", "twist_modulus_pn_nm2"]),
    ("conditions", &["force_pn", "salt_molar", "temperature_k"]),
    ("model", &["construction", "glued_closure", "terms", "entropy_coefficient", "plectoneme_twist_nm"]),
    ("sweep", &["turns_from", "turns_to", "turns_step"]),
    ("solver", &["method", "tolerance", "max_iterations", "start"]),
    ("family", &["key", "values"]),
];

/// The keys a `[family]` may vary: the numeric physical keys of a scene.
pub const FAMILY_KEYS: &[&str] = &[
    "dna.length_nm",
    "dna.bend_modulus_pn_nm2",
    "dna.twist_modulus_pn_nm2",
    "conditions.force_pn",
    "conditions.salt_molar",
    "conditions.temperature_k",
    "model.entropy_coefficient",
    "model.plectoneme_twist_nm",
];

/// At most this many members in a family.
pub const MAX_FAMILY: usize = 20;

/// Why a scene could not be read, parsed or built. Each variant names what is wrong and where.
#[derive(Debug, Error)]
pub enum SceneError {
    /// The text is not valid TOML.
    #[error("TOML syntax error at line {line}, column {col}: {message}")]
    Syntax {
        /// 1-based line.
        line: usize,
        /// 1-based column (in characters).
        col: usize,
        /// What the parser expected.
        message: String,
    },
    /// A key that scene files do not have.
    #[error(
        "unknown key `{key}`{}; valid keys {} are {valid}",
        match line { Some(l) => format!(" at line {l}"), None => " (set by --set)".to_string() },
        if key.contains('.') { "of its table" } else { "at the top level" }
    )]
    UnknownKey {
        /// Dotted name, e.g. `dna.lenght_nm`.
        key: String,
        /// 1-based line in the file; `None` for a key set by an override.
        line: Option<usize>,
        /// The valid keys in that table, comma separated.
        valid: String,
    },
    /// A value of the wrong type, an unknown construction or term name, and similar: the deserializer's
    /// message, where it happened.
    #[error(
        "invalid value{} at line {line}, column {col}: {message}",
        if key.is_empty() { String::new() } else { format!(" of `{key}`") }
    )]
    Type {
        /// The dotted key whose value it is (empty where the line names none).
        key: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        col: usize,
        /// The deserializer's message (it names the valid choices).
        message: String,
    },
    /// A physical or solver parameter out of its range.
    #[error("`{key}` = {} is invalid: valid range is {}", crate::error::show(source.value), source.range)]
    BadValue {
        /// Dotted name, e.g. `conditions.force_pn`.
        key: String,
        /// The library's error (field, value, range).
        #[source]
        source: ParameterError,
    },
    /// Another invalid value (the sweep, the name, repeated terms).
    #[error("`{key}` = {value} is invalid: {range}")]
    Invalid {
        /// Dotted name.
        key: String,
        /// The value, as written.
        value: String,
        /// What is valid.
        range: String,
    },
    /// An override that is not `KEY=VALUE` with a known key and a value of the right type.
    #[error("bad override `--set {spec}`: {reason}")]
    BadOverride {
        /// The override as given.
        spec: String,
        /// What is wrong.
        reason: String,
    },
    /// The scene file could not be read.
    #[error("cannot read scene file `{}`: {source}", path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// The error.
        #[source]
        source: std::io::Error,
    },
}

/// An optional term of G as named in `model.terms`: one of [`OPTIONAL_TERMS`] (each term's `NAME`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct TermName(usize);

impl TermName {
    /// The name as written in a scene file.
    pub fn name(self) -> &'static str {
        OPTIONAL_TERMS[self.0]
    }
    /// Every optional term, in the order of the default list.
    pub fn all() -> Vec<TermName> {
        (0..OPTIONAL_TERMS.len()).map(TermName).collect()
    }
}

impl TryFrom<String> for TermName {
    type Error = String;
    fn try_from(s: String) -> Result<Self, String> {
        OPTIONAL_TERMS.iter().position(|n| *n == s).map(TermName).ok_or_else(|| {
            format!(
                "unknown term `{s}`, expected one of {}",
                OPTIONAL_TERMS.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
            )
        })
    }
}

impl From<TermName> for String {
    fn from(t: TermName) -> String {
        t.name().to_string()
    }
}

/// `[dna]`: the molecule.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DnaSection {
    /// Contour length L in nm.
    pub length_nm: f64,
    /// Bending modulus Kb in pN·nm².
    pub bend_modulus_pn_nm2: f64,
    /// Twisting modulus Kt in pN·nm².
    pub twist_modulus_pn_nm2: f64,
}

impl Default for DnaSection {
    fn default() -> Self {
        let d = Dna::default();
        Self {
            length_nm: d.length_nm,
            bend_modulus_pn_nm2: d.bend_modulus_pn_nm2,
            twist_modulus_pn_nm2: d.twist_modulus_pn_nm2,
        }
    }
}

/// `[conditions]`: force, salt, temperature.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ConditionsSection {
    /// Stretching force F in pN.
    pub force_pn: f64,
    /// 1:1 salt concentration in mol/L.
    pub salt_molar: f64,
    /// Temperature in K.
    pub temperature_k: f64,
}

impl Default for ConditionsSection {
    fn default() -> Self {
        let c = Conditions::default();
        Self { force_pn: c.force_pn, salt_molar: c.salt_molar, temperature_k: c.temperature_k }
    }
}

/// `[model]`: the construction, its terms and parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelSection {
    /// How the plectoneme is built.
    pub construction: Construction,
    /// What closes the glued construction: `"free_energy"` (the minimum of G, the default), `"variational"`
    /// (corrected eq 25; eq 24 with thermal terms) or `"balance"` (corrected eq 17).
    pub glued_closure: GluedClosure,
    /// The optional terms included (each at most once).
    pub terms: Vec<TermName>,
    /// Coefficient of the confinement entropy.
    pub entropy_coefficient: f64,
    /// Marko's plectoneme twist stiffness P in nm (`marko2007` only).
    pub plectoneme_twist_nm: f64,
}

impl Default for ModelSection {
    fn default() -> Self {
        Self {
            construction: Construction::Coexistence,
            glued_closure: GluedClosure::FreeEnergy,
            terms: TermName::all(),
            entropy_coefficient: 1.0,
            plectoneme_twist_nm: 24.0,
        }
    }
}

/// `[sweep]`: the added turns, `turns_from`, `turns_from + turns_step`, … up to `turns_to` (inclusive, to
/// within 10⁻⁹ of a step).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sweep {
    /// First ΔLk.
    pub turns_from: f64,
    /// Last ΔLk.
    pub turns_to: f64,
    /// Step.
    pub turns_step: f64,
}

impl Default for Sweep {
    fn default() -> Self {
        Self { turns_from: 0.0, turns_to: 40.0, turns_step: 0.25 }
    }
}

impl Sweep {
    /// The turn values: finite bounds, `turns_from ≤ turns_to`, `turns_step` finite and > 0, at most
    /// [`MAX_POINTS`] values.
    pub fn turns(&self) -> Result<Vec<f64>, SceneError> {
        let bad = |key: &str, value: f64, range: &str| SceneError::Invalid {
            key: format!("sweep.{key}"),
            value: value.to_string(),
            range: range.to_string(),
        };
        if !self.turns_from.is_finite() {
            return Err(bad("turns_from", self.turns_from, "must be finite"));
        }
        if !self.turns_to.is_finite() {
            return Err(bad("turns_to", self.turns_to, "must be finite"));
        }
        if self.turns_to < self.turns_from {
            return Err(bad(
                "turns_to",
                self.turns_to,
                &format!("must be ≥ sweep.turns_from = {}", self.turns_from),
            ));
        }
        if !(self.turns_step.is_finite() && self.turns_step > 0.0) {
            return Err(bad("turns_step", self.turns_step, "must be finite and > 0"));
        }
        let n = ((self.turns_to - self.turns_from) / self.turns_step + 1e-9).floor();
        if n >= MAX_POINTS as f64 {
            return Err(bad(
                "turns_step",
                self.turns_step,
                &format!(
                    "the sweep would have {} turn values; at most {MAX_POINTS} are allowed \
                     ((turns_to − turns_from)/turns_step < {MAX_POINTS})",
                    n + 1.0
                ),
            ));
        }
        let n = n as usize;
        Ok((0..=n)
            .map(|i| {
                let t = self.turns_from + i as f64 * self.turns_step;
                // the last value is turns_to itself when the step reaches it (within rounding)
                if i == n && (t - self.turns_to).abs() <= 1e-9 * self.turns_step {
                    self.turns_to
                } else {
                    t
                }
            })
            .collect())
    }
}

/// The solver's method; only the SQP minimizer is available.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// The constrained SQP minimizer ([`crate::solve`]).
    #[default]
    Sqp,
}

/// `[solver]`: the minimizer's options.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverSection {
    /// The method (`"sqp"`).
    pub method: Method,
    /// Tolerance on the scaled KKT residual and on ‖c‖∞.
    pub tolerance: f64,
    /// Iteration limit.
    pub max_iterations: u64,
    /// Start of the plectonemic minimizer: `"phase"` (default) or `"generic"` (see [`StartPolicy`]).
    pub start: StartPolicy,
}

impl Default for SolverSection {
    fn default() -> Self {
        let o = SqpOptions::default();
        Self {
            method: Method::Sqp,
            tolerance: o.tolerance,
            max_iterations: o.max_iterations,
            start: StartPolicy::Phase,
        }
    }
}

/// A scene file, deserialized (not yet validated: see [`Scene::build`]).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scene {
    /// Name of the scene, used for the output files (letters, digits, `_`, `-`, `.`; not starting with `.`).
    /// The command line uses the file's stem when it is absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The molecule.
    pub dna: DnaSection,
    /// The conditions.
    pub conditions: ConditionsSection,
    /// The model.
    pub model: ModelSection,
    /// The added turns.
    pub sweep: Sweep,
    /// The solver.
    pub solver: SolverSection,
    /// A family of curves (one per value of one key); empty: one curve.
    pub family: Family,
}

/// `[family]`: one curve per value of one numeric key (the rest of the scene fixed), all drawn on one plot,
/// e.g. `key = "conditions.force_pn"`, `values = [1.0, 2.0, 3.0]` for the paper's Fig. 4 at three forces.
/// An empty `key` (the default) switches the family off: the scene is one curve.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Family {
    /// The dotted key varied, one of [`FAMILY_KEYS`]; it overrides the scene's own value of that key.
    pub key: String,
    /// Its values, 1 to [`MAX_FAMILY`] of them, each valid for the key.
    pub values: Vec<f64>,
}

/// Check a scene name: 1–100 characters among letters, digits, `_`, `-`, `.`, not starting with `.` (it
/// names the output files).
pub fn validate_name(name: &str) -> Result<(), SceneError> {
    let ok = !name.is_empty()
        && name.len() <= 100
        && !name.starts_with('.')
        && name.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'));
    if ok {
        Ok(())
    } else {
        Err(SceneError::Invalid {
            key: "name".into(),
            value: format!("{name:?}"),
            range: "must be 1–100 characters among letters, digits, `_`, `-` and `.`, not starting with `.`"
                .into(),
        })
    }
}

/// The dotted key of a library parameter, for error messages.
fn dotted(field: &str) -> String {
    for (section, keys) in &KEYS[1..] {
        if keys.contains(&field) {
            return format!("{section}.{field}");
        }
    }
    field.to_string()
}

impl Scene {
    /// The optional terms; a term listed twice is an error.
    pub fn terms(&self) -> Result<Terms, SceneError> {
        let names: Vec<&str> = self.model.terms.iter().map(|t| t.name()).collect();
        if names.iter().enumerate().any(|(i, n)| names[..i].contains(n)) {
            return Err(SceneError::Invalid {
                key: "model.terms".into(),
                value: format!(
                    "[{}]",
                    names.iter().map(|t| format!("\"{t}\"")).collect::<Vec<_>>().join(", ")
                ),
                range: "each term may be listed once".into(),
            });
        }
        Ok(Terms::from_names(names).expect("term names are checked when read"))
    }

    /// Validate everything but the family and build the library's [`Setup`].
    pub fn setup(&self) -> Result<Setup, SceneError> {
        if let Some(name) = &self.name {
            validate_name(name)?;
        }
        let terms = self.terms()?;
        let d = self.dna;
        let c = self.conditions;
        let dna = Dna {
            length_nm: d.length_nm,
            bend_modulus_pn_nm2: d.bend_modulus_pn_nm2,
            twist_modulus_pn_nm2: d.twist_modulus_pn_nm2,
        };
        let conditions =
            Conditions { force_pn: c.force_pn, salt_molar: c.salt_molar, temperature_k: c.temperature_k };
        let bad = |e: ParameterError| SceneError::BadValue { key: dotted(e.field), source: e };
        let model = Model::new(dna, conditions, terms, self.model.entropy_coefficient).map_err(bad)?;
        let mut setup = Setup::new(model, self.model.construction).map_err(bad)?;
        setup.glued_closure = self.model.glued_closure;
        setup.plectoneme_twist_nm = self.model.plectoneme_twist_nm;
        setup.solver =
            SqpOptions { tolerance: self.solver.tolerance, max_iterations: self.solver.max_iterations };
        setup.start = self.solver.start;
        setup.validate().map_err(bad)?;
        Ok(setup)
    }

    /// Validate everything (each `[family]` member too) and build the library's [`Setup`] and the turn values
    /// of the sweep.
    pub fn build(&self) -> Result<(Setup, Vec<f64>), SceneError> {
        let setup = self.setup()?;
        let turns = self.sweep.turns()?;
        for (i, (v, member)) in self.family_members()?.into_iter().enumerate() {
            member.setup().map_err(|e| SceneError::Invalid {
                key: format!("family.values[{i}]"),
                value: crate::error::show(v),
                range: format!("a valid `{}` ({e})", self.family.key),
            })?;
        }
        Ok((setup, turns))
    }

    /// The members of the scene's `[family]`, as (value, scene file with that value and no family); empty
    /// when there is no family (an empty `key`, whatever `values` holds). The key must be one of [`FAMILY_KEYS`] and there must be 1 to
    /// [`MAX_FAMILY`] values; each member is validated by [`Scene::build`] like any scene.
    pub fn family_members(&self) -> Result<Vec<(f64, Scene)>, SceneError> {
        let f = &self.family;
        if f.key.is_empty() {
            return Ok(Vec::new());
        }
        if !FAMILY_KEYS.contains(&f.key.as_str()) {
            return Err(SceneError::Invalid {
                key: "family.key".into(),
                value: format!("{:?}", f.key),
                range: format!("must be one of {}", FAMILY_KEYS.join(", ")),
            });
        }
        if f.values.is_empty() || f.values.len() > MAX_FAMILY {
            return Err(SceneError::Invalid {
                key: "family.values".into(),
                value: format!("{} values", f.values.len()),
                range: format!("must list 1 to {MAX_FAMILY} values"),
            });
        }
        // each member names its output file by its value: equal values (0.0 and −0.0 included) would collide
        for (i, v) in f.values.iter().enumerate() {
            if f.values[..i].contains(v) {
                return Err(SceneError::Invalid {
                    key: format!("family.values[{i}]"),
                    value: crate::error::show(*v),
                    range: "must differ from every other value of the family".into(),
                });
            }
        }
        let base = Scene { family: Family::default(), ..self.clone() };
        let toml::Value::Table(doc) = toml::Value::try_from(&base).expect("a scene file serializes") else {
            unreachable!("a scene file serializes to a table")
        };
        f.values
            .iter()
            .map(|&v| {
                let mut d = doc.clone();
                let value = if v.is_finite() { format!("{v:?}") } else { toml_value(&toml::Value::Float(v)) };
                apply_override(&mut d, &format!("{}={value}", f.key))?;
                let member = Scene::deserialize(toml::Value::Table(d)).map_err(|e| SceneError::Invalid {
                    key: "family.values".into(),
                    value: value.clone(),
                    range: e.message().replace('\n', " "),
                })?;
                Ok((v, member))
            })
            .collect()
    }

    /// The scene as TOML, every key written out in the order of [`KEYS`] (what was computed, defaults
    /// included); floats in Rust's shortest round-trip form (`1430.0`, `1e-11`), so the text parses back to
    /// the same scene.
    pub fn to_toml(&self) -> String {
        let doc = toml::Value::try_from(self).expect("a scene file serializes");
        let mut out = String::new();
        for (section, keys) in KEYS {
            let table =
                if section.is_empty() { doc.as_table() } else { doc.get(section).and_then(|t| t.as_table()) };
            let Some(table) = table else { continue };
            if !section.is_empty() {
                out.push_str(&format!("\n[{section}]\n"));
            }
            for key in *keys {
                if let Some(v) = table.get(*key).filter(|v| !v.is_table()) {
                    out.push_str(&format!("{key} = {}\n", toml_value(v)));
                }
            }
        }
        out
    }
}

/// A TOML value as text; floats in their shortest round-trip form.
fn toml_value(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(x) if x.is_nan() => "nan".into(),
        toml::Value::Float(x) if x.is_infinite() => if *x > 0.0 { "inf" } else { "-inf" }.into(),
        toml::Value::Float(x) => format!("{x:?}"),
        toml::Value::Array(a) => format!("[{}]", a.iter().map(toml_value).collect::<Vec<_>>().join(", ")),
        other => other.to_string(),
    }
}

/// 1-based (line, column) of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// The first key of `doc` that scene files do not have, as (dotted key, valid keys of its table).
fn unknown_keys(doc: &toml::Table) -> Vec<(String, String)> {
    let valid = |section: &str| {
        KEYS.iter()
            .find(|(s, _)| *s == section)
            .map(|(_, k)| k.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", "))
    };
    let mut out = Vec::new();
    for (key, value) in doc {
        if !KEYS[0].1.contains(&key.as_str()) {
            out.push((key.clone(), valid("").unwrap_or_default()));
            continue;
        }
        if let (Some(table), Some(keys)) =
            (value.as_table(), KEYS.iter().find(|(s, _)| s == key).map(|(_, k)| *k))
        {
            for sub in table.keys() {
                if !keys.contains(&sub.as_str()) {
                    out.push((format!("{key}.{sub}"), valid(key).unwrap_or_default()));
                }
            }
        }
    }
    out
}

/// Parse TOML text into a document (syntax only).
pub fn parse_document(text: &str) -> Result<toml::Table, SceneError> {
    text.parse::<toml::Table>().map_err(|e| {
        let (line, col) = e.span().map_or((1, 1), |s| line_col(text, s.start));
        SceneError::Syntax { line, col, message: e.message().replace('\n', "; ") }
    })
}

/// Parse a scene file: TOML syntax, unknown keys (with their line) and value types are checked here, the
/// values' ranges by [`Scene::build`].
pub fn parse(text: &str) -> Result<Scene, SceneError> {
    let doc = parse_document(text)?;
    toml::from_str::<Scene>(text).map_err(|e| {
        let (line, col) = e.span().map_or((1, 1), |s| line_col(text, s.start));
        let message = e.message().replace('\n', "; ");
        if let Some(name) = message.strip_prefix("unknown field `").and_then(|m| m.split('`').next()) {
            let unknown = unknown_keys(&doc);
            let found = unknown.iter().find(|(k, _)| k.rsplit('.').next() == Some(name)).or(unknown.first());
            if let Some((key, valid)) = found {
                return SceneError::UnknownKey { key: key.clone(), line: Some(line), valid: valid.clone() };
            }
        }
        SceneError::Type { key: key_at(text, line), line, col, message }
    })
}

/// The dotted key assigned on 1-based `line` of a scene's text: `section.key` from the line's `key = …` and the
/// last `[section]` header above it (empty if the line assigns none).
fn key_at(text: &str, line: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let Some(here) = lines.get(line.wrapping_sub(1)) else { return String::new() };
    let Some((leaf, _)) = here.split_once('=') else { return String::new() };
    let leaf = leaf.trim();
    let section = lines[..line - 1]
        .iter()
        .rev()
        .find_map(|l| l.trim().strip_prefix('[').and_then(|r| r.strip_suffix(']')).map(str::trim));
    match section {
        Some(sec) if !sec.is_empty() => format!("{sec}.{leaf}"),
        _ => leaf.to_string(),
    }
}

/// Apply one override `KEY=VALUE` to a document. KEY is a dotted scene key (`dna.length_nm`, `name`);
/// VALUE is a TOML value (`1000`, `nan`, `"marko2007"`, `["tails", "entropy"]`), or else taken as a bare
/// string (`marko2007`); for `model.terms` a bare value is a comma-separated list (`tails,end_loop`). Tables on the path are created as needed. The key must be one scene files have.
pub fn apply_override(doc: &mut toml::Table, spec: &str) -> Result<(), SceneError> {
    let bad = |reason: String| SceneError::BadOverride { spec: spec.to_string(), reason };
    let Some((key, value)) = spec.split_once('=') else {
        return Err(bad("expected KEY=VALUE, e.g. `dna.length_nm=1000`".into()));
    };
    let key = key.trim();
    let path: Vec<&str> = key.split('.').collect();
    if path
        .iter()
        .any(|p| p.is_empty() || !p.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-'))
    {
        return Err(bad(format!("`{key}` is not a dotted key such as `dna.length_nm`")));
    }
    let known = match path.as_slice() {
        ["name"] => true,
        [section, leaf] => KEYS[1..].iter().any(|(s, k)| s == section && k.contains(leaf)),
        _ => false,
    };
    if let [section] = path.as_slice() {
        if let Some((_, keys)) = KEYS[1..].iter().find(|(s, _)| s == section) {
            return Err(bad(format!(
                "`{section}` is a table: set one of its keys, e.g. `{section}.{}`",
                keys[0]
            )));
        }
    }
    if !known {
        let section = if path.len() > 1 { path[0] } else { "" };
        let valid = KEYS
            .iter()
            .find(|(s, _)| *s == section)
            .map_or(KEYS[0].1, |(_, k)| *k)
            .iter()
            .map(|k| format!("`{k}`"))
            .collect::<Vec<_>>()
            .join(", ");
        return Err(SceneError::UnknownKey { key: key.to_string(), line: None, valid });
    }
    let value = value.trim();
    let parsed = format!("v = {value}")
        .parse::<toml::Table>()
        .ok()
        .filter(|t| t.len() == 1)
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| {
            if key == "model.terms" {
                // a bare, comma-separated list of term names
                let names = value.split(',').map(str::trim).filter(|n| !n.is_empty());
                toml::Value::Array(names.map(|n| toml::Value::String(n.into())).collect())
            } else {
                toml::Value::String(value.to_string())
            }
        });
    let mut table = doc;
    for (i, part) in path.iter().enumerate() {
        if i + 1 == path.len() {
            table.insert(part.to_string(), parsed);
            break;
        }
        let entry = table.entry(part.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        table = match entry {
            toml::Value::Table(t) => t,
            other => return Err(bad(format!("`{part}` is a {}, not a table", other.type_str()))),
        };
    }
    Ok(())
}

/// Read a scene from `text` with `overrides` applied in order: the text alone is checked first (so that
/// an error in the file reports its line), then each override, then the result.
pub fn load(text: &str, overrides: &[String]) -> Result<Scene, SceneError> {
    let mut file = parse(text)?;
    if overrides.is_empty() {
        return Ok(file);
    }
    let mut doc = parse_document(text)?;
    for spec in overrides {
        apply_override(&mut doc, spec)?;
        file = Scene::deserialize(toml::Value::Table(doc.clone())).map_err(|e| SceneError::BadOverride {
            spec: spec.clone(),
            reason: e.message().replace('\n', " "),
        })?;
    }
    Ok(file)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wrong_type_names_its_key() {
        let e = parse("name = \"x\"\n[dna]\nlength_nm = \"long\"\n").unwrap_err();
        assert!(matches!(&e, SceneError::Type { key, line: 3, .. } if key == "dna.length_nm"), "{e:?}");
        assert!(e.to_string().contains("`dna.length_nm`"), "{e}");
    }

    #[test]
    fn line_col_counts_from_one() {
        assert_eq!(line_col("ab\ncd", 0), (1, 1));
        assert_eq!(line_col("ab\ncd", 4), (2, 2));
    }

    #[test]
    fn keys_match_the_serde_records() {
        // every listed key is accepted by the deserializer, so KEYS and the records agree
        let file = Scene { name: Some("x".into()), ..Scene::default() };
        let doc: toml::Table = file.to_toml().parse().unwrap();
        for (section, keys) in KEYS {
            for key in *keys {
                let present = if section.is_empty() {
                    doc.contains_key(*key)
                } else {
                    doc[*section].as_table().unwrap().contains_key(*key)
                };
                assert!(present, "{section}.{key}");
            }
        }
        assert!(unknown_keys(&doc).is_empty());
    }
}
