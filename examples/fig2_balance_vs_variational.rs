//! The paper's Fig. 2 scene: the zero-temperature glued plectoneme by the balance of forces and moments
//! (corrected eq 17) and by the variational pitch-angle equation (corrected eq 25), for F ∈ {0.5, 1, 2, 3, 4} pN,
//! L ∈ {1000, 1250, 1500} nm, Kb = 205 pN nm², Kt = 431 pN nm².
//!
//! Condition used (Fig. 2's "at the critical torque" is ambiguous): for each (F, L, method) the added link ΔLk,
//! rounded to 0.1 turn, at which that method's plectoneme holds 40 % of the length. The torque-prescribed
//! reading (M3 = √(2KbF), i.e. b = √2) is tested below: neither closure has a solution there.
//!
//! Run: `cargo run --release --example fig2_balance_vs_variational` → table on stdout, `out/fig2.csv`,
//! `out/fig2_radius.svg`, `out/fig2_length_turns.svg`.
use plectoneme::energy::Terms;
use plectoneme::params::Dna;
use plectoneme::plectoneme::glued::{
    first_tangency_root, loop_state, solve, universal_helix, Cut, GluedMethod, GluedScene,
};
use plectoneme::plot::{Chart, Series};
use plectoneme::solve::SqpOptions;
use std::f64::consts::PI;
use std::fmt::Write as _;

const KB: f64 = 205.0;
const KT: f64 = 431.0;

/// ΔLk (to 0.1 turn) at which the method's long-rod plectoneme holds `frac` of the length.
fn delta_lk_for_fraction(f: f64, l: f64, method: GluedMethod, frac: f64) -> f64 {
    let (b, s1) = universal_helix(method).expect("universal helix");
    let c = Cut::new(b, -700.0, s1).expect("cut");
    let lt = l / (KB / f).sqrt();
    let m = frac * lt / 2.0 / c.helix_length(1.0);
    let dlk = b * lt / (2.0 * PI * KT / KB) + c.end_loop.writhe() + 2.0 * m * c.alpha.sin();
    (dlk * 10.0).round() / 10.0
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let forces = [0.5, 1.0, 2.0, 3.0, 4.0];
    let lengths = [1000.0, 1250.0, 1500.0];
    let mut csv = String::from(
        "# fig2: glued plectoneme, balance (corrected eq 17) vs variational (corrected eq 25); Kb = 205, Kt = 431\n\
         force_pn,length_nm,method,delta_lk,radius_nm,pitch_angle_deg,turns,plectoneme_length_nm,torque_pn_nm,extension_nm,max_residual,iterations\n",
    );
    println!("glued plectoneme at zero temperature (Kb = {KB} pN nm², Kt = {KT} pN nm²); ΔLk chosen per method for a 40 % plectoneme");
    println!(
        "{:>5} {:>6} {:>12} {:>6} {:>9} {:>8} {:>8} {:>9} {:>9} {:>9}",
        "F", "L", "method", "ΔLk", "r (nm)", "α (°)", "m", "2L2 (nm)", "M3", "ext (nm)"
    );
    let mut radius: Vec<Vec<(f64, f64)>> = vec![Vec::new(); 6];
    let mut lengths_series: Vec<Vec<(f64, f64)>> = vec![Vec::new(); 6];
    let mut turns_series: Vec<Vec<(f64, f64)>> = vec![Vec::new(); 6];
    let mut ratios = Vec::new();
    for (il, &l) in lengths.iter().enumerate() {
        for &f in &forces {
            let mut pair = Vec::new();
            for (im, method) in [GluedMethod::Balance, GluedMethod::Variational].into_iter().enumerate() {
                let dlk = delta_lk_for_fraction(f, l, method, 0.4);
                let dna = Dna { length_nm: l, bend_modulus_pn_nm2: KB, twist_modulus_pn_nm2: KT };
                let p = solve(&GluedScene::new(dna, f, dlk)?, method)?;
                let res = p.residuals.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                println!(
                    "{f:>5} {l:>6} {:>12} {dlk:>6.1} {:>9.4} {:>8.3} {:>8.4} {:>9.2} {:>9.4} {:>9.2}",
                    format!("{method:?}"),
                    p.radius_nm,
                    p.pitch_angle_rad.to_degrees(),
                    p.turns,
                    p.plectoneme_length_nm,
                    p.torque_pn_nm,
                    p.extension_nm
                );
                writeln!(
                    csv,
                    "{f},{l},{method:?},{dlk},{},{},{},{},{},{},{res:e},{}",
                    p.radius_nm,
                    p.pitch_angle_rad.to_degrees(),
                    p.turns,
                    p.plectoneme_length_nm,
                    p.torque_pn_nm,
                    p.extension_nm,
                    p.iterations
                )?;
                let k = 2 * il + im;
                radius[k].push((f, p.radius_nm));
                lengths_series[k].push((f, p.plectoneme_length_nm));
                turns_series[k].push((f, p.turns));
                pair.push(p);
            }
            // minimize_free_energy at the balance method's ΔLk: the glued family's free-energy minimum
            let dlk = delta_lk_for_fraction(f, l, GluedMethod::Balance, 0.4);
            let dna = Dna { length_nm: l, bend_modulus_pn_nm2: KB, twist_modulus_pn_nm2: KT };
            let eq = plectoneme::minimize_free_energy(
                &GluedScene::new(dna, f, dlk)?,
                Terms::default(),
                SqpOptions::default(),
            )?;
            println!(
                "{f:>5} {l:>6} {:>12} {dlk:>6.1} {:>9} {:>8} {:>8.1e} {:>9.2} {:>9.4} {:>9.2}   G = {:.4} pN nm (balance plectoneme: {:.4}), eq 25 residual {:.3}",
                "min G", "—", "—", eq.state.turns, eq.state.plectoneme_length_nm, eq.state.torque_pn_nm, eq.state.extension_nm,
                eq.free_energy_pn_nm, pair[0].free_energy_pn_nm(&GluedScene::new(dna, f, delta_lk_for_fraction(f, l, GluedMethod::Balance, 0.4))?, Terms::default())?, eq.pitch_angle_residual
            );
            writeln!(
                csv,
                "{f},{l},minimize_free_energy,{dlk},,,{},{},{},{},{:e},{}",
                eq.state.turns,
                eq.state.plectoneme_length_nm,
                eq.state.torque_pn_nm,
                eq.state.extension_nm,
                eq.kkt_residual,
                eq.iterations
            )?;
            // and at the variational method's ΔLk, where the loop alone would need b ≥ 1.1885 (or not):
            let dlk_v = delta_lk_for_fraction(f, l, GluedMethod::Variational, 0.4);
            let scene_v = GluedScene::new(dna, f, dlk_v)?;
            let g_v = pair[1].free_energy_pn_nm(&scene_v, Terms::default())?;
            match plectoneme::minimize_free_energy(&scene_v, Terms::default(), SqpOptions::default()) {
                Ok(eq) => println!(
                    "{f:>5} {l:>6} {:>12} {dlk_v:>6.1} {:>9} {:>8} {:>8.1e} {:>9.2} {:>9.4} {:>9.2}   G = {:.4} pN nm (variational plectoneme: {g_v:.4})",
                    "min G", "—", "—", eq.state.turns, eq.state.plectoneme_length_nm, eq.state.torque_pn_nm,
                    eq.state.extension_nm, eq.free_energy_pn_nm
                ),
                Err(plectoneme::SolveError::Domain(e)) if e.range.contains("lowest at its edge") => {
                    let ls = loop_state(&scene_v)
                        .map(|ls| format!("; the plain end loop, b = {:.4}: G = {:.4}", ls.b, ls.free_energy_pn_nm))
                        .unwrap_or_default();
                    println!(
                        "{f:>5} {l:>6} {:>12} {dlk_v:>6.1}   no minimum inside the glued family: G falls to its edge \
                         b → 1.1885, the cut's fold (variational plectoneme: G = {g_v:.4} pN nm{ls})",
                        "min G"
                    )
                }
                Err(e) => return Err(e.into()),
            }
            let (b, v) = (&pair[0], &pair[1]);
            ratios.push((
                v.radius_nm / b.radius_nm,
                v.torque_pn_nm / b.torque_pn_nm,
                v.pitch_angle_rad / b.pitch_angle_rad,
            ));
        }
    }
    let (rr, rm, ra) = ratios[0];
    let spread =
        ratios.iter().map(|r| (r.0 / rr - 1.0).abs().max((r.1 / rm - 1.0).abs())).fold(0.0, f64::max);
    println!(
        "\nvariational/balance at every (F, L): r ×{rr:.6}, M3 ×{rm:.6}, α ×{ra:.6} (spread over the grid {spread:.1e}): \
         the two closures are different problems (docs/model.md)"
    );
    // the torque-prescribed reading: b = √2 (M3 = √(2 Kb F)), long rod
    let b = 2f64.sqrt();
    match first_tangency_root(b, -700.0).ok() {
        None => println!(
            "torque-prescribed reading M3 = √(2KbF) (b = √2): eq 13 has no root on the loop (the tangency point \
             exists only for b < 1.1885), so no glued plectoneme exists at that torque"
        ),
        Some(s1) => {
            let c = Cut::new(b, -700.0, s1)?;
            println!(
                "torque-prescribed reading b = √2: eq 17 residual {:.3}, eq 25 residual {:.3} at the tangency point",
                c.balance_residual(),
                c.pitch_residual()
            );
        }
    }
    println!(
        "minimize_free_energy (rows \"min G\", at each method's ΔLk): on the glued family G falls monotonically \
         with b (dG/db = (h − b)(2/c − L̃/kt) + P·h′ < 0), to the plectoneme-free end loop (m → 0) where the loop \
         holds the link with b < 1.1885, else to the family's edge; neither eq 17 nor eq 25 holds at the minimum \
         (docs/model.md §3)"
    );

    std::fs::create_dir_all("out")?;
    std::fs::write("out/fig2.csv", csv)?;
    let names = |what: &str| {
        lengths
            .iter()
            .flat_map(|l| ["balance", "variational"].map(|m| format!("{what} L = {l} nm, {m}")))
            .collect::<Vec<_>>()
    };
    let mut series: Vec<Series> = radius
        .into_iter()
        .zip(names("r"))
        .map(|(points, name)| Series { name, points, dashed: false })
        .collect();
    let r1 = series[0].points[1].1; // balance at F = 1
    series.push(Series {
        name: "∝ F^(−1/2)".into(),
        points: (0..=20).map(|i| 0.4 * 1.12f64.powi(i)).map(|f| (f, r1 / f.sqrt())).collect(),
        dashed: true,
    });
    let chart = Chart {
        title: "Fig. 2a: plectoneme radius vs force".into(),
        x_label: "F (pN)".into(),
        y_label: "r (nm)".into(),
        log_x: true,
        log_y: true,
        series,
        ..Chart::default()
    };
    std::fs::write("out/fig2_radius.svg", chart.to_svg(760.0, 480.0))?;
    let mut s2: Vec<Series> = lengths_series
        .into_iter()
        .zip(names("2L2"))
        .map(|(points, name)| Series { name, points, dashed: false })
        .collect();
    s2.extend(turns_series.into_iter().zip(names("100·m")).map(|(points, name)| Series {
        name,
        points: points.into_iter().map(|(f, m)| (f, 100.0 * m)).collect(),
        dashed: true,
    }));
    let chart = Chart {
        title: "Fig. 2b, c: helix length 2L2 (nm) and turns m (×100) vs force".into(),
        x_label: "F (pN)".into(),
        y_label: "2L2 (nm), 100·m".into(),
        series: s2,
        ..Chart::default()
    };
    std::fs::write("out/fig2_length_turns.svg", chart.to_svg(760.0, 480.0))?;
    println!("wrote out/fig2.csv, out/fig2_radius.svg, out/fig2_length_turns.svg");
    Ok(())
}
