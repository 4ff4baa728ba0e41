//! `plectoneme`: the command-line tool. The default job (what `cargo run --release` does) computes the default
//! scene — the paper's Fig. 5a conditions, L = 1430 nm, Kb = 175, Kt = 411 pN·nm², F = 3 pN, 0.14 M — as a
//! zero-temperature rotation-extension curve of the glued model: at each added link, the plectoneme-free end
//! loop (the free-energy minimum of the glued family), and the glued plectoneme by the balance (corrected eq 17)
//! and variational (corrected eq 25) closures where they exist. It prints a table and writes a CSV and two plots.
//! (The thermal model and the command-line options come with later work.)
use plectoneme::params::{Conditions, Derived, Dna};
use plectoneme::plectoneme::glued::{loop_state, solve, straight_state, GluedMethod, GluedScene};
use plectoneme::plot::{Chart, Series};
use std::fmt::Write as _;
use std::path::Path;
use std::process::ExitCode;

/// One state at one turn value: (index into STATES, extension nm, torque pN·nm, helix (r nm, α°, m, 2L2 nm) if
/// any, G pN·nm).
type Row = (usize, f64, f64, Option<[f64; 4]>, f64);

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let t0 = std::time::Instant::now();
    let dna = Dna::default();
    let cond = Conditions::default();
    let derived = Derived::new(&dna, &cond)?;
    let f = cond.force_pn;
    println!(
        "plectoneme {} — default scene (the paper's Fig. 5a conditions), zero temperature",
        env!("CARGO_PKG_VERSION")
    );
    println!(
        "molecule L = {} nm, Kb = {} pN·nm², Kt = {} pN·nm²; F = {f} pN, salt {} M, T = {} K (kT = {:.4} pN·nm, λ = {:.3} nm)",
        dna.length_nm, dna.bend_modulus_pn_nm2, dna.twist_modulus_pn_nm2, cond.salt_molar, cond.temperature_k,
        derived.kt_pn_nm, derived.lambda_nm
    );
    let mut csv = format!(
        "# plectoneme {} default scene: L = {} nm, Kb = {}, Kt = {} pN nm^2, F = {f} pN, zero temperature (glued model)\n\
         # states: straight = twisted straight rod; loop = plectoneme-free end loop (free-energy minimum of the glued family); balance, variational = glued plectoneme\n\
         turns,state,extension_nm,torque_pn_nm,radius_nm,pitch_angle_deg,plectoneme_turns,plectoneme_length_nm,free_energy_pn_nm\n",
        env!("CARGO_PKG_VERSION"), dna.length_nm, dna.bend_modulus_pn_nm2, dna.twist_modulus_pn_nm2
    );
    let mut ext: [Vec<(f64, f64)>; 4] = Default::default();
    let mut torque: [Vec<(f64, f64)>; 4] = Default::default();
    let mut failed = Vec::new();
    let mut lowest: Vec<(f64, &str, f64)> = Vec::new();
    println!(
        "\n{:>6} {:>12} {:>10} {:>10} {:>8} {:>7} {:>7} {:>9} {:>11}",
        "turns", "state", "ext (nm)", "M3 (pN nm)", "r (nm)", "α (°)", "m", "2L2 (nm)", "G (pN nm)"
    );
    const STATES: [&str; 4] = ["loop", "balance", "variational", "straight"];
    let n = 120;
    for i in 1..=n {
        let dlk = 0.25 * i as f64;
        let scene = GluedScene::new(dna, f, dlk)?;
        let mut rows: Vec<Row> = Vec::new();
        if let Ok((m3, g)) = straight_state(&scene) {
            rows.push((3, dna.length_nm, m3, None, g));
        }
        match loop_state(&scene) {
            Ok(s) => rows.push((0, s.extension_nm, s.torque_pn_nm, None, s.free_energy_pn_nm)),
            // outside its existence range the loop state is a typed domain error, not a failure
            Err(plectoneme::SolveError::Domain(_)) => {}
            Err(e) => failed.push(format!("turns {dlk}, loop: {e}")),
        }
        for (k, method) in [(1, GluedMethod::Balance), (2, GluedMethod::Variational)] {
            // the glued plectoneme exists only between its first turn and the length limit
            if let Ok(p) = solve(&scene, method) {
                let g = p.free_energy_pn_nm(&scene, plectoneme::energy::Terms::default())?;
                let helix = [p.radius_nm, p.pitch_angle_rad.to_degrees(), p.turns, p.plectoneme_length_nm];
                rows.push((k, p.extension_nm, p.torque_pn_nm, Some(helix), g));
            }
        }
        for &(k, e, m3, helix, g) in &rows {
            let name = STATES[k];
            let [r, a, m, l2] = helix.map_or([f64::NAN, f64::NAN, 0.0, 0.0], |h| h);
            let opt = |v: f64| if v.is_nan() { String::new() } else { v.to_string() };
            writeln!(csv, "{dlk},{name},{e},{m3},{},{},{m},{l2},{g}", opt(r), opt(a))?;
            ext[k].push((dlk, e));
            torque[k].push((dlk, m3));
            if i % 8 == 0 {
                let opt = |v: f64, w: usize, d: usize| {
                    if v.is_nan() {
                        String::new()
                    } else {
                        format!("{v:>w$.d$}")
                    }
                };
                println!(
                    "{dlk:>6.2} {name:>12} {e:>10.2} {m3:>10.3} {:>8} {:>7} {m:>7.3} {l2:>9.1} {g:>11.2}",
                    opt(r, 8, 3),
                    opt(a, 7, 2)
                );
            }
        }
        if let Some(&(k, _, _, _, g)) = rows.iter().min_by(|x, y| x.4.total_cmp(&y.4)) {
            lowest.push((dlk, STATES[k], g));
        }
    }
    let cross = lowest.windows(2).find(|w| w[0].1 == "straight" && w[1].1 != "straight");
    if let Some(w) = cross {
        println!(
            "\nlowest free energy: straight rod up to {} turns, then the {} (the zero-temperature buckling transition lies between {} and {} turns)",
            w[0].0, w[1].1, w[0].0, w[1].0
        );
    }
    let above = lowest.iter().filter(|l| l.1 == "balance" || l.1 == "variational").count();
    println!("turns at which a glued plectoneme has the lowest free energy: {above} of {}", lowest.len());
    let out = Path::new("out");
    std::fs::create_dir_all(out)?;
    let names = [
        "end loop (glued-family G min.)",
        "glued, balance (eq 17)",
        "glued, variational (eq 25)",
        "straight rod",
    ];
    let chart = |title: &str, y: &str, data: &[Vec<(f64, f64)>; 4]| Chart {
        title: title.into(),
        x_label: "added turns ΔLk".into(),
        y_label: y.into(),
        series: data
            .iter()
            .zip(names)
            .map(|(p, n)| Series { name: n.into(), points: p.clone(), dashed: false })
            .collect(),
        ..Chart::default()
    };
    std::fs::write(out.join("default.csv"), csv)?;
    std::fs::write(
        out.join("default_extension.svg"),
        chart("Extension vs turns (1430 nm, 3 pN, T = 0)", "extension (nm)", &ext).to_svg(760.0, 460.0),
    )?;
    std::fs::write(
        out.join("default_torque.svg"),
        chart("Torque vs turns (1430 nm, 3 pN, T = 0)", "torque M3 (pN·nm)", &torque).to_svg(760.0, 460.0),
    )?;
    println!(
        "\n{} turn values: {} straight, {} loop, {} balance, {} variational states; {} failed{}",
        n,
        ext[3].len(),
        ext[0].len(),
        ext[1].len(),
        ext[2].len(),
        failed.len(),
        if failed.is_empty() { String::new() } else { format!(": {}", failed.join("; ")) }
    );
    println!(
        "(each state exists only in its range: straight rod below the buckling torque, end loop for 1 < ΔLk < L/(πλKt/Kb), \
         glued plectonemes from their first turn to the length limit; docs/model.md §3)"
    );
    println!(
        "wrote table out/default.csv and plots out/default_extension.svg, out/default_torque.svg ({:.2} s)",
        t0.elapsed().as_secs_f64()
    );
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
