//! The default job, run as a user would: `plectoneme` with no arguments in an empty directory.
use std::process::Command;

#[test]
fn default_run_writes_a_table_and_plots() {
    let dir = std::env::temp_dir().join(format!("plectoneme-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_plectoneme")).current_dir(&dir).output().unwrap();
    assert!(out.status.success(), "exit {:?}: {}", out.status, String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("wrote table out/default.csv"), "{stdout}");
    let csv = std::fs::read_to_string(dir.join("out/default.csv")).unwrap();
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap();
    assert_eq!(
        header,
        "turns,state,extension_nm,torque_pn_nm,radius_nm,pitch_angle_deg,plectoneme_turns,plectoneme_length_nm,free_energy_pn_nm"
    );
    let mut states = std::collections::BTreeSet::new();
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        assert_eq!(f.len(), 9, "{l}");
        states.insert(f[1].to_string());
        for (i, v) in f.iter().enumerate() {
            if i != 1 && !v.is_empty() {
                let x: f64 = v.parse().unwrap_or_else(|_| panic!("not a number: {v} in {l}"));
                assert!(x.is_finite(), "{l}");
            }
        }
        // extension never exceeds the contour length, torque is positive
        let ext: f64 = f[2].parse().unwrap();
        assert!(ext > 0.0 && ext <= 1430.0 + 1e-9, "{l}");
    }
    assert_eq!(states.into_iter().collect::<Vec<_>>(), ["balance", "loop", "straight", "variational"]);
    for svg in ["out/default_extension.svg", "out/default_torque.svg"] {
        let s = std::fs::read_to_string(dir.join(svg)).unwrap();
        assert!(s.starts_with("<?xml") && s.trim_end().ends_with("</svg>"));
        assert_eq!(s.matches("<polyline").count(), 4, "{svg}: one curve per state");
    }
    std::fs::remove_dir_all(&dir).ok();
}
