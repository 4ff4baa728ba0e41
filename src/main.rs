//! `plectoneme`: the command-line tool. Until the plectoneme solver lands, the default job computes the
//! localizing end loop of the default molecule (the paper's Fig. 5a conditions) at the paper's critical torque
//! √(2·Kb·F), fitted to the molecule's length, prints it, and writes a table and a plot.
use plectoneme::params::{Conditions, Derived, Dna};
use plectoneme::plot::{Chart, Series};
use plectoneme::rod::EndLoop;
use std::fmt::Write as _;
use std::path::Path;
use std::process::ExitCode;

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let dna = Dna::default();
    let cond = Conditions::default();
    let derived = Derived::new(&dna, &cond)?;
    let (f, kb) = (cond.force_pn, dna.bend_modulus_pn_nm2);
    let m3 = (2.0 * kb * f).sqrt();
    let lp = EndLoop::with_length(f, kb, m3, dna.length_nm)?;
    let lambda = lp.lambda_nm();
    let (_, m1) = lp.parameter();

    println!("plectoneme {} — end loop of the default molecule", env!("CARGO_PKG_VERSION"));
    println!(
        "molecule: L = {} nm, Kb = {} pN·nm², Kt = {} pN·nm²; F = {} pN, salt {} M, T = {} K (kT = {:.4} pN·nm)",
        dna.length_nm,
        kb,
        dna.twist_modulus_pn_nm2,
        f,
        cond.salt_molar,
        cond.temperature_k,
        derived.kt_pn_nm
    );
    println!("twist moment M3 = √(2·Kb·F) = {m3:.4} pN·nm (b = M3·λ/Kb = {:.6})", lp.b());
    println!("λ = √(Kb/F) = {lambda:.4} nm; loop fitted to L1 = L: z1 = {:.9}, z3 − 1 = {:.3e}, m1 = {m1:.3e}, form {:?}",
        lp.z1(), lp.z3_minus_1(), lp.form());
    println!(
        "loop: writhe {:.6}, extension deficit {:.4} nm (extension {:.4} nm), bending energy {:.4} pN·nm ({:.3} kT)",
        lp.writhe(),
        lp.extension_deficit_nm(),
        dna.length_nm - lp.extension_deficit_nm(),
        lp.bending_energy_pn_nm(),
        lp.bending_energy_pn_nm() / derived.kt_pn_nm
    );

    // Table over the loop's core |βs/λ| ≤ 8 plus the whole molecule at coarser spacing.
    let half = lp.half_length_nm().unwrap_or(0.5 * dna.length_nm).min(0.5 * dna.length_nm);
    let core = (5.0 * lambda / lp.beta()).min(half);
    let mut csv = String::from(
        "# end loop of the default molecule (plectoneme, see README); units nm, 1/nm, pN·nm\n\
         s_nm,x_nm,y_nm,z_nm,tangent_z,curvature_per_nm,moment_x_pn_nm,moment_y_pn_nm\n",
    );
    let mut xz = Vec::new();
    let mut yz = Vec::new();
    let n = 400;
    println!(
        "\n{:>10} {:>10} {:>10} {:>11} {:>10} {:>12}",
        "s (nm)", "X (nm)", "Y (nm)", "Z (nm)", "Z′", "κ (1/nm)"
    );
    for i in 0..=n {
        let s = -core + 2.0 * core * i as f64 / n as f64;
        let p = lp.position(s)?;
        let t = lp.tangent(s)?;
        let k = lp.curvature(s)?;
        let m = lp.moment(s)?;
        writeln!(csv, "{s},{},{},{},{},{k},{},{}", p[0], p[1], p[2], t[2], m[0], m[1])?;
        xz.push((p[2], p[0]));
        yz.push((p[2], p[1]));
        if i % 40 == 0 {
            println!("{s:>10.3} {:>10.4} {:>10.4} {:>11.4} {:>10.6} {k:>12.6}", p[0], p[1], p[2], t[2]);
        }
    }
    let out = Path::new("out");
    std::fs::create_dir_all(out)?;
    let csv_path = out.join("end_loop.csv");
    std::fs::write(&csv_path, csv)?;
    let chart = Chart {
        title: format!("End loop, F = {f} pN, M3 = {m3:.2} pN·nm (λ = {lambda:.2} nm)"),
        x_label: "Z (nm, along the force)".into(),
        y_label: "transverse position (nm)".into(),
        equal_aspect: true,
        series: vec![
            Series { name: "X(Z)".into(), points: xz, dashed: false },
            Series { name: "Y(Z)".into(), points: yz, dashed: false },
        ],
        ..Chart::default()
    };
    let svg_path = out.join("end_loop.svg");
    std::fs::write(&svg_path, chart.to_svg(800.0, 420.0))?;
    println!("\nwrote table {} ({} rows) and plot {}", csv_path.display(), n + 1, svg_path.display());
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
