//! `plectoneme`: the command line. Without arguments it computes the built-in `default` scene's curve (the
//! paper's Fig. 5a conditions) into `out/`; `plectoneme curve SCENE` does the same for any scene,
//! `plectoneme solve SCENE --turns X` reports one equilibrium per branch, `plectoneme scenes` lists the
//! built-in scenes. The reference is `docs/cli.md`.
//!
//! Exit codes: 0 success; 1 a solver failure (the outputs are still written, the failed points named);
//! 2 bad input (nothing is written).
use clap::{Args, Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use plectoneme::curve::{compute, Branch, Buckling, BucklingKind, Curve, FailedPoint, Point, Scene};
use plectoneme::plot::{Chart, Series};
use plectoneme::scene::{self, SceneError, SceneFile};
use serde_json::json;
use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Shape and energetics of twisted, stretched DNA: rotation-extension and torque curves.
///
/// Without a command, computes the built-in `default` scene's curve into out/ (same as `plectoneme curve`).
#[derive(Parser, Debug)]
#[command(
    name = "plectoneme",
    version,
    about,
    long_about,
    after_help = "Exit codes: 0 success; 1 a solver failure (outputs still written, failed points named); \
                  2 bad input (nothing written). Reference: docs/cli.md."
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Compute the extension and torque vs added turns of a scene; write NAME.csv, NAME.svg and
    /// NAME_torque.svg into the output directory.
    Curve(CurveArgs),
    /// Solve one equilibrium per branch at one value of the added turns; print every observable, each
    /// energy term, the residuals and which branch is stable.
    Solve(SolveArgs),
    /// List the built-in scenes, or print one as TOML (a starting point for a scene file).
    Scenes {
        /// A built-in scene to print.
        name: Option<String>,
    },
}

#[derive(Args, Debug)]
struct SceneArgs {
    /// A scene file (TOML), or a built-in scene name: default, fig2, fig3, fig4, fig5a, fig4_forces,
    /// fig5a_lengths (`plectoneme scenes` lists them).
    #[arg(default_value = "default")]
    scene: String,
    /// Override a scene key before the scene is checked, e.g. `dna.length_nm=1000` or
    /// `model.construction=marko2007` (VALUE is a TOML value, or else a bare string). Repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

#[derive(Args, Debug)]
struct CurveArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// Output directory (created if needed).
    #[arg(long, value_name = "DIR", default_value = "out")]
    out: PathBuf,
    /// Print one JSON object on stdout instead of the summary.
    #[arg(long)]
    json: bool,
}

#[derive(Args, Debug)]
struct SolveArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// Added turns ΔLk.
    #[arg(long, allow_negative_numbers = true)]
    turns: f64,
    /// Print one JSON object on stdout instead of the report.
    #[arg(long)]
    json: bool,
}

/// How a run ends, with its exit code.
enum Failure {
    /// Bad input (exit 2): nothing was written.
    Input(String),
    /// The run failed (exit 1): a solver failure (outputs written) or an output that could not be written.
    Run(String),
}

impl From<SceneError> for Failure {
    fn from(e: SceneError) -> Self {
        Failure::Input(e.to_string())
    }
}

/// A scene resolved from the command line.
struct Loaded {
    /// The scene as read, overrides applied, name resolved.
    file: SceneFile,
    /// Where it came from, for the summary ("built-in" or the path).
    origin: String,
    name: String,
    scene: Scene,
    turns: Vec<f64>,
    /// The `[family]` members (value, scene file, scene); empty for a single curve.
    members: Vec<(f64, SceneFile, Scene)>,
}

fn load(args: &SceneArgs) -> Result<Loaded, Failure> {
    let is_name = !args.scene.contains(['/', '\\']) && !args.scene.ends_with(".toml");
    let (text, origin, stem) = match scene::builtin(&args.scene) {
        Some(text) if is_name => (text.to_string(), "built-in".to_string(), args.scene.clone()),
        _ => {
            let path = Path::new(&args.scene);
            let text = std::fs::read_to_string(path).map_err(|source| {
                let mut msg = SceneError::Io { path: path.to_path_buf(), source }.to_string();
                if is_name {
                    let names: Vec<&str> = scene::BUILTIN.iter().map(|(n, _)| *n).collect();
                    write!(
                        msg,
                        " (and no built-in scene is called `{}`: built-ins are {})",
                        args.scene,
                        names.join(", ")
                    )
                    .ok();
                }
                Failure::Input(msg)
            })?;
            let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
            (text, args.scene.clone(), stem)
        }
    };
    let in_file = |e: SceneError| {
        if origin == "built-in" {
            Failure::Input(format!("scene `{}`: {e}", args.scene))
        } else {
            Failure::Input(format!("{}: {e}", args.scene))
        }
    };
    let mut file = match scene::parse(&text) {
        Ok(_) => scene::load(&text, &args.set)?,
        Err(e) => return Err(in_file(e)),
    };
    let name = match &file.name {
        Some(n) => n.clone(),
        None => {
            scene::validate_name(&stem).map_err(|_| {
                Failure::Input(format!(
                    "{}: the scene has no `name` and the file name `{stem}` cannot name the outputs: \
                     add `name = \"...\"` (letters, digits, `_`, `-`, `.`)",
                    args.scene
                ))
            })?;
            stem
        }
    };
    file.name = Some(name.clone());
    let (scene, turns) = file.build()?;
    let members = file
        .family_members()?
        .into_iter()
        .map(|(v, f)| f.build().map(|(sc, _)| (v, f, sc)))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Loaded { file, origin, name, scene, turns, members })
}

/// A progress bar on stderr, drawn only when stderr is a terminal and the run has taken more than a second.
struct Progress {
    bar: ProgressBar,
    start: Instant,
    shown: bool,
    terminal: bool,
}

impl Progress {
    fn new(len: usize) -> Self {
        let bar = ProgressBar::with_draw_target(Some(len as u64), ProgressDrawTarget::hidden());
        if let Ok(style) =
            ProgressStyle::with_template("{bar:40} {pos}/{len} turn values, {elapsed} (eta {eta})")
        {
            bar.set_style(style);
        }
        Self { bar, start: Instant::now(), shown: false, terminal: std::io::stderr().is_terminal() }
    }

    fn update(&mut self, done: usize) {
        if !self.shown && self.terminal && self.start.elapsed() > Duration::from_secs(1) {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
            self.shown = true;
        }
        self.bar.set_position(done as u64);
    }

    fn finish(self) {
        self.bar.finish_and_clear();
    }
}

/// How many computed points lie on a branch.
fn points_on(curve: &Curve, branch: Branch) -> usize {
    curve.points.iter().filter(|p| p.branch == branch).count()
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| x.to_string())
}

fn one_line(s: &str) -> String {
    s.replace(['\n', '\r'], " ")
}

fn describe_failed(f: &FailedPoint) -> String {
    format!("turns {}, {} branch: {}", f.turns, f.branch.name(), one_line(&f.reason))
}

fn kind_name(k: BucklingKind) -> &'static str {
    match k {
        BucklingKind::FreeEnergyCrossing => "free_energy_crossing",
        BucklingKind::StabilityLimit => "stability_limit",
        BucklingKind::Continuous => "continuous",
    }
}

fn describe_buckling(b: &Buckling) -> String {
    let mut s = format!(
        "{} turns ({}): extension jump {} nm, torque jump {} pN·nm, torque plateau {} pN·nm, slope {} nm/turn",
        b.turns,
        kind_name(b.kind),
        b.extension_jump_nm,
        b.torque_jump_pn_nm,
        b.torque_plateau_pn_nm,
        b.slope_nm_per_turn
    );
    if let Some(r) = b.radius_nm {
        write!(s, ", r = {r} nm").ok();
    }
    if let Some(a) = b.pitch_angle_deg {
        write!(s, ", α = {a}°").ok();
    }
    s
}

fn terms_list(file: &SceneFile) -> String {
    let names: Vec<String> = file
        .model
        .terms
        .iter()
        .map(|t| serde_json::to_value(t).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default())
        .collect();
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

fn construction_name(file: &SceneFile) -> String {
    serde_json::to_value(file.model.construction)
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default()
}

/// The header lines of the human summaries.
fn describe_scene(l: &Loaded) -> String {
    let f = &l.file;
    format!(
        "molecule    L = {} nm, Kb = {} pN·nm², Kt = {} pN·nm²\n\
         conditions  F = {} pN, salt {} M, T = {} K\n\
         model       {}; terms: {}",
        f.dna.length_nm,
        f.dna.bend_modulus_pn_nm2,
        f.dna.twist_modulus_pn_nm2,
        f.conditions.force_pn,
        f.conditions.salt_molar,
        f.conditions.temperature_k,
        construction_name(f),
        terms_list(f),
    )
}

/// The CSV: `#` comment lines (version, scene as TOML, convergence report), then the header and one row per
/// computed point.
fn csv_table(name: &str, file: &SceneFile, turn_values: usize, curve: &Curve, seconds: f64) -> String {
    let mut s = String::new();
    writeln!(s, "# plectoneme {VERSION}: rotation-extension and torque curve of scene `{name}`").ok();
    writeln!(s, "# scene (as computed, every key written out):").ok();
    for line in file.to_toml().lines() {
        writeln!(s, "{}", if line.is_empty() { "#".to_string() } else { format!("# {line}") }).ok();
    }
    writeln!(
        s,
        "# points: {} ({} straight, {} plectoneme) at {} turn values; failed points: {}; {seconds:.3} s",
        curve.points.len(),
        points_on(curve, Branch::Straight),
        points_on(curve, Branch::Plectoneme),
        turn_values,
        curve.failed.len()
    )
    .ok();
    for f in &curve.failed {
        writeln!(s, "# failed: {}", describe_failed(f)).ok();
    }
    match &curve.buckling {
        Some(b) => writeln!(s, "# buckling: {}", describe_buckling(b)).ok(),
        None => writeln!(s, "# buckling: none in the sweep").ok(),
    };
    let range = |r: Option<(f64, f64)>| r.map_or("nowhere".to_string(), |(a, b)| format!("turns {a} to {b}"));
    writeln!(
        s,
        "# straight branch: {} (metastable: {}); plectonemic branch: {} (metastable: {})",
        range(curve.straight_range),
        range(curve.straight_metastable),
        range(curve.plectoneme_range),
        range(curve.plectoneme_metastable)
    )
    .ok();
    for n in &curve.notes {
        writeln!(s, "# note: {}", one_line(n)).ok();
    }
    // every term any point reports, in order of first appearance: one energy column each
    let mut names: Vec<&str> = Vec::new();
    for (n, _) in curve.points.iter().flat_map(|p| &p.terms) {
        if !names.contains(&n.as_str()) {
            names.push(n);
        }
    }
    s.push_str(
        "turns,state,extension_nm,torque_pn_nm,radius_nm,pitch_angle_deg,plectoneme_turns,plectoneme_length_nm,\
         free_energy_pn_nm,stable,slope_nm_per_turn",
    );
    for n in &names {
        write!(s, ",energy_{n}_pn_nm").ok();
    }
    s.push('\n');
    for p in &curve.points {
        write!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{}",
            p.turns,
            p.branch.name(),
            p.extension_nm,
            p.torque_pn_nm,
            fmt_opt(p.radius_nm),
            fmt_opt(p.pitch_angle_deg),
            p.plectoneme_turns,
            p.plectoneme_length_nm,
            p.free_energy_pn_nm,
            p.stable,
            p.slope_nm_per_turn
        )
        .ok();
        for n in &names {
            write!(s, ",{}", fmt_opt(p.terms.iter().find(|t| t.0 == *n).map(|t| t.1))).ok();
        }
        s.push('\n');
    }
    s
}

/// Both branches of one observable vs turns, and the buckling point as a vertical segment between the two
/// branches' values there (widened to 3 % of the plot's height where the jump is smaller).
fn chart(
    l: &Loaded,
    curve: &Curve,
    at_buckling: &[Point],
    what: &str,
    y_label: &str,
    value: fn(&Point) -> f64,
) -> Chart {
    let branch = |b: Branch| -> Vec<(f64, f64)> {
        curve.points.iter().filter(|p| p.branch == b).map(|p| (p.turns, value(p))).collect()
    };
    let mut series = vec![
        Series { name: "straight".into(), points: branch(Branch::Straight), dashed: false },
        Series { name: "plectoneme".into(), points: branch(Branch::Plectoneme), dashed: false },
    ];
    if let Some(b) = &curve.buckling {
        let ys: Vec<f64> = at_buckling.iter().map(value).filter(|y| y.is_finite()).collect();
        if !ys.is_empty() {
            let all: Vec<f64> = curve.points.iter().map(value).filter(|y| y.is_finite()).collect();
            let span =
                all.iter().cloned().fold(f64::MIN, f64::max) - all.iter().cloned().fold(f64::MAX, f64::min);
            let (mut lo, mut hi) =
                (ys.iter().cloned().fold(f64::MAX, f64::min), ys.iter().cloned().fold(f64::MIN, f64::max));
            let min_len = 0.03 * span.max(1e-9);
            if hi - lo < min_len {
                let c = 0.5 * (lo + hi);
                (lo, hi) = (c - 0.5 * min_len, c + 0.5 * min_len);
            }
            series.push(Series {
                name: format!("buckling at {:.3} turns", b.turns),
                points: vec![(b.turns, lo), (b.turns, hi)],
                dashed: true,
            });
        }
    }
    let f = &l.file;
    Chart {
        title: format!(
            "{}: {what} vs turns (L = {} nm, F = {} pN, {})",
            l.name,
            f.dna.length_nm,
            f.conditions.force_pn,
            construction_name(f)
        ),
        x_label: "added turns ΔLk".into(),
        y_label: y_label.into(),
        series,
        ..Chart::default()
    }
}

/// Write `contents` to a temporary file beside `path` (renamed onto `path` once every output is written).
fn write_temp(path: &Path, contents: &str) -> std::io::Result<PathBuf> {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    std::fs::write(&tmp, contents)?;
    Ok(tmp)
}

/// Check that `dir` is (or can be made) a directory, before anything is computed.
fn prepare_out(dir: &Path) -> Result<(), Failure> {
    if dir.exists() && !dir.is_dir() {
        return Err(Failure::Input(format!("--out `{}` exists and is not a directory", dir.display())));
    }
    std::fs::create_dir_all(dir)
        .map_err(|e| Failure::Input(format!("--out `{}`: cannot create the directory: {e}", dir.display())))
}

/// The stderr message of a run with failed points; `csv` is the table that lists them all, if one was written.
fn failure_message(failed: &[FailedPoint], csv: Option<&Path>) -> String {
    let mut s = match csv {
        Some(p) => format!(
            "{} point(s) failed (outputs written; each is a `# failed:` line of {}):",
            failed.len(),
            p.display()
        ),
        None => format!("{} point(s) failed:", failed.len()),
    };
    const SHOWN: usize = 20;
    for f in failed.iter().take(SHOWN) {
        write!(s, "\n  {}", describe_failed(f)).ok();
    }
    if failed.len() > SHOWN {
        write!(s, "\n  … and {} more (all are listed in `failed` with --json)", failed.len() - SHOWN).ok();
    }
    s
}

/// Write every (path, contents) through temporary files, renamed into place only once all are written.
fn write_all(contents: &[(&PathBuf, String)]) -> Result<(), Failure> {
    let mut tmps = Vec::new();
    for (path, text) in contents {
        match write_temp(path, text) {
            Ok(tmp) => tmps.push((tmp, *path)),
            Err(e) => {
                for (t, _) in &tmps {
                    std::fs::remove_file(t).ok();
                }
                return Err(Failure::Run(format!("cannot write `{}`: {e}", path.display())));
            }
        }
    }
    for (i, (tmp, path)) in tmps.iter().enumerate() {
        if let Err(e) = std::fs::rename(tmp, path) {
            for (t, _) in &tmps[i..] {
                std::fs::remove_file(t).ok();
            }
            return Err(Failure::Run(format!("cannot write `{}`: {e}", path.display())));
        }
    }
    Ok(())
}

/// The JSON fields that describe one computed curve (buckling point, branches, failures, notes).
fn curve_fields(curve: &Curve, turn_values: usize) -> serde_json::Map<String, serde_json::Value> {
    let b = curve.buckling.as_ref();
    let v = json!({
        "buckling_turns": b.map(|b| b.turns),
        "buckling_kind": b.map(|b| kind_name(b.kind)),
        "extension_jump_nm": b.map(|b| b.extension_jump_nm),
        "torque_jump_pn_nm": b.map(|b| b.torque_jump_pn_nm),
        "torque_plateau_pn_nm": b.map(|b| b.torque_plateau_pn_nm),
        "slope_nm_per_turn": b.map(|b| b.slope_nm_per_turn),
        "radius_nm": b.and_then(|b| b.radius_nm),
        "pitch_angle_deg": b.and_then(|b| b.pitch_angle_deg),
        "turn_values": turn_values,
        "points": curve.points.len(),
        "straight_points": points_on(curve, Branch::Straight),
        "plectoneme_points": points_on(curve, Branch::Plectoneme),
        "straight_range": curve.straight_range.map(|(a, b)| [a, b]),
        "plectoneme_range": curve.plectoneme_range.map(|(a, b)| [a, b]),
        "straight_metastable": curve.straight_metastable.map(|(a, b)| [a, b]),
        "plectoneme_metastable": curve.plectoneme_metastable.map(|(a, b)| [a, b]),
        "failed_points": curve.failed.len(),
        "failed": curve.failed.iter().map(|f| json!({
            "turns": f.turns, "branch": f.branch.name(), "reason": f.reason
        })).collect::<Vec<_>>(),
        "notes": curve.notes,
    });
    match v {
        serde_json::Value::Object(m) => m,
        _ => unreachable!("a JSON object literal"),
    }
}

/// One member of a `[family]` run.
struct MemberRun {
    value: f64,
    file: SceneFile,
    curve: Curve,
    /// Both branches exactly at the buckling point (empty without one), for the vertical jump.
    at_buckling: Vec<Point>,
    csv_path: PathBuf,
    seconds: f64,
}

/// A family member's value as a label with its symbol and unit (`F = 2 pN`), the value in the crate's compact
/// form (plain for 1e-4 ≤ |v| < 1e6, scientific otherwise: 1e-300 is not 300 digits).
fn family_label(key: &str, v: f64) -> String {
    let v = plectoneme::error::show(v);
    match key {
        "dna.length_nm" => format!("L = {v} nm"),
        "dna.bend_modulus_pn_nm2" => format!("Kb = {v} pN·nm²"),
        "dna.twist_modulus_pn_nm2" => format!("Kt = {v} pN·nm²"),
        "conditions.force_pn" => format!("F = {v} pN"),
        "conditions.salt_molar" => format!("salt {v} M"),
        "conditions.temperature_k" => format!("T = {v} K"),
        "model.plectoneme_twist_nm" => format!("P = {v} nm"),
        _ => format!("{} = {v}", key.rsplit('.').next().unwrap_or_default()),
    }
}

/// The family's observable vs turns: one series per member, its stable state at each turn value (the
/// curve an experiment follows; the buckling jump is the step between its two branches).
fn family_chart(
    l: &Loaded,
    runs: &[MemberRun],
    what: &str,
    y_label: &str,
    value: fn(&Point) -> f64,
) -> Chart {
    let series = runs
        .iter()
        .map(|r| {
            let mut points: Vec<(f64, f64)> =
                r.curve.points.iter().filter(|p| p.stable).map(|p| (p.turns, value(p))).collect();
            // the jump drawn vertically at the buckling point: the branch stable before it first
            if let Some(b) = &r.curve.buckling {
                let before = r.curve.points.iter().rfind(|p| p.stable && p.turns < b.turns);
                let mut jump: Vec<&Point> = r.at_buckling.iter().collect();
                jump.sort_by_key(|p| before.is_none_or(|q| q.branch != p.branch));
                let at = points.partition_point(|&(t, _)| t < b.turns);
                points.splice(at..at, jump.iter().map(|p| (b.turns, value(p))));
            }
            Series { name: family_label(&l.file.family.key, r.value), points, dashed: false }
        })
        .collect();
    Chart {
        title: format!(
            "{}: {what} vs turns, one curve per {} ({})",
            l.name,
            l.file.family.key,
            construction_name(&l.file)
        ),
        x_label: "added turns ΔLk".into(),
        y_label: y_label.into(),
        series,
        ..Chart::default()
    }
}

/// `curve` on a scene with a `[family]`: one curve per member, one table each (NAME_KEY_VALUE.csv), and the
/// members' stable curves together on NAME.svg and NAME_torque.svg.
fn family_cmd(args: &CurveArgs, l: &Loaded) -> Result<(), Failure> {
    let leaf = l.file.family.key.rsplit('.').next().unwrap_or_default();
    let t0 = Instant::now();
    let n = l.turns.len();
    let mut progress = Progress::new(n * l.members.len());
    let mut runs = Vec::new();
    for (i, (value, file, scene)) in l.members.iter().enumerate() {
        let t = Instant::now();
        let curve = compute(scene, &l.turns, &mut |done| progress.update(i * n + done));
        let at_buckling = match &curve.buckling {
            Some(b) => compute(scene, &[b.turns], &mut |_| {}).points,
            None => Vec::new(),
        };
        runs.push(MemberRun {
            value: *value,
            file: file.clone(),
            curve,
            at_buckling,
            csv_path: args.out.join(format!("{}_{leaf}_{}.csv", l.name, plectoneme::error::show(*value))),
            seconds: t.elapsed().as_secs_f64(),
        });
    }
    progress.finish();
    let seconds = t0.elapsed().as_secs_f64();
    let svg_path = args.out.join(format!("{}.svg", l.name));
    let torque_path = args.out.join(format!("{}_torque.svg", l.name));
    let mut contents: Vec<(&PathBuf, String)> =
        runs.iter().map(|r| (&r.csv_path, csv_table(&l.name, &r.file, n, &r.curve, r.seconds))).collect();
    contents.push((
        &svg_path,
        family_chart(l, &runs, "extension", "extension (nm)", |p| p.extension_nm).to_svg(760.0, 460.0),
    ));
    contents.push((
        &torque_path,
        family_chart(l, &runs, "torque", "torque (pN·nm)", |p| p.torque_pn_nm).to_svg(760.0, 460.0),
    ));
    write_all(&contents)?;
    if args.json {
        let members: Vec<serde_json::Value> = runs
            .iter()
            .map(|r| {
                let mut m = curve_fields(&r.curve, n);
                m.insert("value".into(), json!(r.value));
                m.insert("seconds".into(), json!(r.seconds));
                m.insert("csv".into(), json!(r.csv_path.to_string_lossy()));
                serde_json::Value::Object(m)
            })
            .collect();
        let out = json!({
            "scene": l.name,
            "version": VERSION,
            "family_key": l.file.family.key,
            "members": members,
            "seconds": seconds,
            "svg": svg_path.to_string_lossy(),
            "torque_svg": torque_path.to_string_lossy(),
        });
        println!("{out}");
    } else {
        println!("plectoneme {VERSION} — scene `{}` ({})", l.name, l.origin);
        println!("{}", describe_scene(l));
        let s = &l.file.sweep;
        println!("sweep       {} to {} turns, step {} ({n} values)", s.turns_from, s.turns_to, s.turns_step);
        let values: Vec<String> = runs.iter().map(|r| plectoneme::error::show(r.value)).collect();
        println!(
            "family      {} = {} (each overrides the value above)",
            l.file.family.key,
            values.join(", ")
        );
        for r in &runs {
            let b = match &r.curve.buckling {
                Some(b) => format!(
                    "buckling at {:.4} turns, extension jump {:.2} nm, slope {:.2} nm/turn, torque plateau {:.3} pN·nm",
                    b.turns, b.extension_jump_nm, b.slope_nm_per_turn, b.torque_plateau_pn_nm
                ),
                None => "no buckling in the sweep".into(),
            };
            println!("  {}: {b}; {} failed", family_label(&l.file.family.key, r.value), r.curve.failed.len());
            for note in &r.curve.notes {
                println!("    note: {}", one_line(note));
            }
        }
        println!("time        {seconds:.3} s");
        for r in &runs {
            println!("wrote table {}", r.csv_path.display());
        }
        println!("wrote plot {}", svg_path.display());
        println!("wrote plot {}", torque_path.display());
    }
    let failed: Vec<String> = runs
        .iter()
        .filter(|r| !r.curve.failed.is_empty())
        .map(|r| {
            let label = family_label(&l.file.family.key, r.value);
            format!("{label}: {}", failure_message(&r.curve.failed, Some(&r.csv_path)))
        })
        .collect();
    if failed.is_empty() {
        Ok(())
    } else {
        Err(Failure::Run(failed.join("\n")))
    }
}

fn curve_cmd(args: &CurveArgs) -> Result<(), Failure> {
    let l = load(&args.scene)?;
    prepare_out(&args.out)?;
    if !l.members.is_empty() {
        return family_cmd(args, &l);
    }
    let t0 = Instant::now();
    let mut progress = Progress::new(l.turns.len());
    let curve = compute(&l.scene, &l.turns, &mut |done| progress.update(done));
    progress.finish();
    let seconds = t0.elapsed().as_secs_f64();
    // both branches exactly at the buckling point, for its marker
    let at_buckling = match &curve.buckling {
        Some(b) => compute(&l.scene, &[b.turns], &mut |_| {}).points,
        None => Vec::new(),
    };
    let csv_path = args.out.join(format!("{}.csv", l.name));
    let svg_path = args.out.join(format!("{}.svg", l.name));
    let torque_path = args.out.join(format!("{}_torque.svg", l.name));
    let contents = [
        (&csv_path, csv_table(&l.name, &l.file, l.turns.len(), &curve, seconds)),
        (
            &svg_path,
            chart(&l, &curve, &at_buckling, "extension", "extension (nm)", |p| p.extension_nm)
                .to_svg(760.0, 460.0),
        ),
        (
            &torque_path,
            chart(&l, &curve, &at_buckling, "torque", "torque (pN·nm)", |p| p.torque_pn_nm)
                .to_svg(760.0, 460.0),
        ),
    ];
    write_all(&contents)?;
    let b = curve.buckling.as_ref();
    if args.json {
        let mut out = curve_fields(&curve, l.turns.len());
        out.insert("scene".into(), json!(l.name));
        out.insert("version".into(), json!(VERSION));
        out.insert("seconds".into(), json!(seconds));
        out.insert("csv".into(), json!(csv_path.to_string_lossy()));
        out.insert("svg".into(), json!(svg_path.to_string_lossy()));
        out.insert("torque_svg".into(), json!(torque_path.to_string_lossy()));
        println!("{}", serde_json::Value::Object(out));
    } else {
        println!("plectoneme {VERSION} — scene `{}` ({})", l.name, l.origin);
        println!("{}", describe_scene(&l));
        let s = &l.file.sweep;
        println!(
            "sweep       {} to {} turns, step {} ({} values)",
            s.turns_from,
            s.turns_to,
            s.turns_step,
            l.turns.len()
        );
        match b {
            Some(b) => {
                let kind = match b.kind {
                    BucklingKind::FreeEnergyCrossing => "free-energy crossing",
                    BucklingKind::StabilityLimit => "stability limit of the straight branch",
                    BucklingKind::Continuous => "continuous",
                };
                println!("buckling    at {:.4} turns ({kind})", b.turns);
                println!(
                    "            extension jump {:.2} nm, torque jump {:.3} pN·nm",
                    b.extension_jump_nm, b.torque_jump_pn_nm
                );
                println!(
                    "            slope {:.2} nm/turn, torque plateau {:.3} pN·nm",
                    b.slope_nm_per_turn, b.torque_plateau_pn_nm
                );
                let geometry = match (b.radius_nm, b.pitch_angle_deg) {
                    (Some(r), Some(a)) => format!("r = {r:.3} nm, α = {a:.2}°"),
                    _ => "no helix geometry in this construction".into(),
                };
                println!("            {geometry}");
            }
            None => println!("buckling    none in the sweep"),
        }
        println!(
            "points      {} ({} straight, {} plectoneme); {} failed",
            curve.points.len(),
            points_on(&curve, Branch::Straight),
            points_on(&curve, Branch::Plectoneme),
            curve.failed.len()
        );
        for n in &curve.notes {
            println!("note        {}", one_line(n));
        }
        println!("time        {seconds:.3} s");
        println!("wrote table {}", csv_path.display());
        println!("wrote plot {}", svg_path.display());
        println!("wrote plot {}", torque_path.display());
    }
    if curve.failed.is_empty() {
        Ok(())
    } else {
        Err(Failure::Run(failure_message(&curve.failed, Some(&csv_path))))
    }
}

fn point_json(p: &Point) -> serde_json::Value {
    let map = |v: &[(String, f64)]| {
        serde_json::Value::Object(v.iter().map(|(k, x)| (k.clone(), json!(x))).collect())
    };
    json!({
        "branch": p.branch.name(),
        "stable": p.stable,
        "turns": p.turns,
        "extension_nm": p.extension_nm,
        "torque_pn_nm": p.torque_pn_nm,
        "radius_nm": p.radius_nm,
        "pitch_angle_deg": p.pitch_angle_deg,
        "plectoneme_turns": p.plectoneme_turns,
        "plectoneme_length_nm": p.plectoneme_length_nm,
        "free_energy_pn_nm": p.free_energy_pn_nm,
        "slope_nm_per_turn": p.slope_nm_per_turn,
        "terms": map(&p.terms),
        "residuals": map(&p.residuals),
    })
}

fn solve_cmd(args: &SolveArgs) -> Result<(), Failure> {
    if !args.turns.is_finite() {
        return Err(Failure::Input(format!("--turns = {} is invalid: valid range is finite", args.turns)));
    }
    let l = load(&args.scene)?;
    if !l.members.is_empty() {
        let key = &l.file.family.key;
        return Err(Failure::Input(format!(
            "`solve` computes one scene, and this one has a [family] over `{key}`: pick a member with \
             `--set {key}=VALUE --set family.key=` (an empty family.key switches the family off)"
        )));
    }
    let t0 = Instant::now();
    let curve = compute(&l.scene, &[args.turns], &mut |_| {});
    let seconds = t0.elapsed().as_secs_f64();
    let stable = curve.points.iter().find(|p| p.stable).map(|p| p.branch.name());
    if args.json {
        let out = json!({
            "scene": l.name,
            "version": VERSION,
            "turns": args.turns,
            "stable": stable,
            "branches": curve.points.iter().map(point_json).collect::<Vec<_>>(),
            "failed_points": curve.failed.len(),
            "failed": curve.failed.iter().map(|f| json!({
                "turns": f.turns, "branch": f.branch.name(), "reason": f.reason
            })).collect::<Vec<_>>(),
            "notes": curve.notes,
            "seconds": seconds,
        });
        println!("{out}");
    } else {
        println!("plectoneme {VERSION} — scene `{}` ({}), ΔLk = {} turns", l.name, l.origin, args.turns);
        println!("{}", describe_scene(&l));
        for p in &curve.points {
            println!(
                "\n{} branch ({})",
                p.branch.name(),
                if p.stable { "stable: lowest free energy" } else { "metastable" }
            );
            println!("  extension            {} nm", p.extension_nm);
            println!("  torque               {} pN·nm", p.torque_pn_nm);
            println!("  free energy G        {} pN·nm", p.free_energy_pn_nm);
            println!("  slope d(ext)/d(ΔLk)  {} nm/turn", p.slope_nm_per_turn);
            if let Some(r) = p.radius_nm {
                println!("  helix radius r       {r} nm");
            }
            if let Some(a) = p.pitch_angle_deg {
                println!("  pitch angle α        {a}°");
            }
            if p.branch == Branch::Plectoneme {
                println!("  plectoneme turns m   {}", p.plectoneme_turns);
                println!("  plectoneme length    {} nm", p.plectoneme_length_nm);
            }
            print_named(
                "terms (pN·nm)",
                "terms                (not reported by this construction)",
                &p.terms,
                false,
            );
            print_named("residuals", "residuals            (none: closed form)", &p.residuals, true);
        }
        if curve.points.is_empty() {
            println!("\nno branch exists at {} turns", args.turns);
        }
        match (stable, curve.points.len()) {
            (Some(s), 2) => {
                let g: Vec<f64> = curve.points.iter().map(|p| p.free_energy_pn_nm).collect();
                println!("\nstable: {s} (free energies differ by {} pN·nm)", (g[0] - g[1]).abs());
            }
            (Some(s), _) => println!("\nstable: {s} (the only branch here)"),
            _ => {}
        }
        for n in &curve.notes {
            println!("note: {}", one_line(n));
        }
        println!("({seconds:.3} s)");
    }
    if curve.failed.is_empty() {
        Ok(())
    } else {
        Err(Failure::Run(failure_message(&curve.failed, None)))
    }
}

fn scenes_cmd(name: Option<&str>) -> Result<(), Failure> {
    match name {
        Some(n) => match scene::builtin(n) {
            Some(text) => {
                print!("{text}");
                Ok(())
            }
            None => Err(Failure::Input(format!(
                "no built-in scene `{n}`: built-ins are {}",
                scene::BUILTIN.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
            ))),
        },
        None => {
            let width = scene::BUILTIN.iter().map(|(n, _)| n.len()).max().unwrap_or(0);
            for (n, text) in scene::BUILTIN {
                // the first comment line describes the scene
                let about = text.lines().next().and_then(|l| l.strip_prefix("# ")).unwrap_or("");
                println!("{n:<width$} {about}");
            }
            Ok(())
        }
    }
}

/// Rust ignores SIGPIPE, so printing into a closed pipe (`plectoneme scenes fig4 | head -1`) would panic;
/// the default action ends the process quietly, as other command-line tools do.
fn restore_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called once at the start of main, before any other thread exists; SIG_DFL is a valid action.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn main() -> ExitCode {
    restore_sigpipe();
    let cli = Cli::parse();
    let result = match &cli.command {
        None => curve_cmd(&CurveArgs {
            scene: SceneArgs { scene: "default".into(), set: Vec::new() },
            out: PathBuf::from("out"),
            json: false,
        }),
        Some(Command::Curve(a)) => curve_cmd(a),
        Some(Command::Solve(a)) => solve_cmd(a),
        Some(Command::Scenes { name }) => scenes_cmd(name.as_deref()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
        Err(Failure::Run(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(1)
        }
    }
}

/// Print a named list of values under `title` (scientific notation if `sci`), or `empty` if there is none.
fn print_named(title: &str, empty: &str, list: &[(String, f64)], sci: bool) {
    if list.is_empty() {
        println!("  {empty}");
        return;
    }
    println!("  {title}");
    for (k, v) in list {
        if sci {
            println!("    {k:<34} {v:e}");
        } else {
            println!("    {k:<34} {v}");
        }
    }
}
