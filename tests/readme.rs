//! The README's library example, as written there, and the default-scene numbers it quotes (rounded as
//! printed: buckling 18.85 turns, jump 92.6 nm, plateau 24.78 pN·nm, slope −30.20 nm/turn, r 2.09 nm, α 63.1°;
//! the paper's glued construction, closed by its pitch-angle equation: −91.4 nm/turn).
use plectoneme::prelude::*;

#[test]
fn readme_library_example_runs_and_its_numbers_hold() -> Result<(), Box<dyn std::error::Error>> {
    // the README's example: the default scene (the paper's Fig. 5a), one equilibrium and one curve
    let scene = Scene::default();
    let eq = minimize_free_energy(&scene, 25.0, Start::Cold)?;
    let setup = scene.setup()?;
    let turns: Vec<f64> = (0..=160).map(|i| 0.25 * i as f64).collect();
    let curve = compute_curve(&setup, &turns, &mut |_| {});
    let b = curve.buckling.unwrap();
    // the default scene is the library's default model with the coexistence construction
    let direct = Setup::new(
        Model::new(Dna::default(), Conditions::default(), Terms::default(), 1.0)?,
        Construction::Coexistence,
    )?;
    assert_eq!(setup, direct);
    // each quoted number to its printed precision (half a unit in the last digit)
    let close = |v: f64, want: f64, half_ulp: f64| (v - want).abs() <= half_ulp;
    assert!(close(b.turns, 18.85, 0.005), "{}", b.turns);
    assert!(close(b.extension_jump_nm, 92.6, 0.05), "{}", b.extension_jump_nm);
    assert!(close(b.torque_plateau_pn_nm, 24.78, 0.005), "{}", b.torque_plateau_pn_nm);
    assert!(close(b.slope_nm_per_turn, -30.20, 0.005), "{}", b.slope_nm_per_turn);
    assert!(close(b.radius_nm.unwrap(), 2.09, 0.005));
    assert!(close(b.pitch_angle_deg.unwrap(), 63.1, 0.05));
    assert!(curve.failed.is_empty());
    // the single equilibrium is on the torque plateau of the curve, and a converged minimum
    assert_eq!(eq.construction, Construction::Coexistence);
    assert!((eq.torque_pn_nm - b.torque_plateau_pn_nm).abs() < 1e-9);
    assert!(eq.plectoneme_turns > 0.0 && eq.kkt_residual < 1e-9);
    // the same equilibrium through the setup (what minimize_free_energy calls)
    let again = setup.minimize(25.0, Start::Cold)?;
    assert_eq!(again.torque_pn_nm, eq.torque_pn_nm);
    assert_eq!(again.extension_nm, eq.extension_nm);
    Ok(())
}

#[test]
fn readme_glued_slope_with_the_papers_closure() -> Result<(), Box<dyn std::error::Error>> {
    // "the paper's glued construction: −61.3, ours −91.4": the glued plectoneme closed by eq 24 at the default
    // scene; its branch is never the lower-G state, so the slope is the plectonemic branch's (constant on it)
    let mut setup = Scene::default().setup()?;
    setup.construction = Construction::Glued;
    setup.glued_closure = GluedClosure::Variational;
    let turns: Vec<f64> = (0..=160).map(|i| 0.25 * i as f64).collect();
    let curve = compute_curve(&setup, &turns, &mut |_| {});
    assert!(curve.failed.is_empty(), "{:?}", curve.failed);
    let slopes: Vec<f64> =
        curve.points.iter().filter(|p| p.radius_nm.is_some()).map(|p| p.slope_nm_per_turn).collect();
    assert!(slopes.len() > 10, "{}", slopes.len());
    for s in &slopes {
        assert!((s - -91.4).abs() <= 0.05, "{s}");
    }
    Ok(())
}
