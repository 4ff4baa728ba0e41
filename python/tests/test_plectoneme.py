"""The Python package against the command line (same library calls, so the same numbers), and its API:
overrides, errors, dtypes, `turns=`, scenes, families, the GIL, pandas, the example."""

import csv
import io
import json
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import plectoneme
from plectoneme import SceneError, SolveError

from conftest import ROOT

# The CSV's numbers are Rust's shortest round-trip form (`{:?}`), so each reads back to the very double the
# library computed, and both sides run the same compiled code paths: equality is expected bit for bit. The
# 1e-12 relative tolerance (of the issue) only allows for a float-formatting difference, none is seen.
CLI_RTOL = 1e-12

FLOAT_COLUMNS_WITH_GAPS = {"radius_nm", "pitch_angle_deg", "kkt_residual"}
BOOL_COLUMNS = {"stable", "verified"}
TEXT_COLUMNS = {"state"}


def read_cli_table(path: Path):
    """The CLI's CSV: (header, rows as lists of str), the `#` lines skipped."""
    lines = [line for line in path.read_text().splitlines() if not line.startswith("#")]
    rows = list(csv.reader(io.StringIO("\n".join(lines))))
    return rows[0], rows[1:]


def assert_equals_table(c: plectoneme.Curve, header, rows):
    assert list(c.columns) == header
    assert len(c) == len(rows)
    worst = 0.0
    for j, name in enumerate(header):
        cells = [r[j] for r in rows]
        got = c[name]
        if name in TEXT_COLUMNS:
            assert got.tolist() == cells, name
        elif name in BOOL_COLUMNS:
            assert got.tolist() == [x == "true" for x in cells], name
        else:
            want = np.array([float(x) if x else np.nan for x in cells])
            assert np.array_equal(np.isnan(got), np.isnan(want)), f"{name}: NaN where the CSV cell is empty"
            ok = ~np.isnan(want)
            diff = np.abs(got[ok] - want[ok])
            scale = np.maximum(np.abs(want[ok]), 1e-300)
            if diff.size:
                worst = max(worst, float(np.max(diff / scale)))
            np.testing.assert_allclose(got[ok], want[ok], rtol=CLI_RTOL, atol=0, err_msg=name)
    return worst


def without(d: dict, *keys: str) -> dict:
    return {k: v for k, v in d.items() if k not in keys}


# --- the command line's numbers --------------------------------------------------------------------------


def test_default_curve_equals_the_cli_table(cli, tmp_path):
    out = json.loads(cli("curve", "--out", str(tmp_path), "--json"))
    header, rows = read_cli_table(Path(out["csv"]))
    c = plectoneme.curve()
    worst = assert_equals_table(c, header, rows)
    assert worst == 0.0, f"largest relative difference {worst:e}: expected bit-identical numbers"
    # the summary is the CLI's JSON but for the paths it wrote and the wall time
    assert without(c.summary, "seconds") == without(out, "seconds", "csv", "svg", "torque_svg")
    assert c.buckling[0]["turns"] == pytest.approx(18.854, abs=5e-4)  # the README's figure
    assert c.buckling[0]["kind"] == "free_energy_crossing"


def test_buckling_alone_is_the_summarys(cli, tmp_path):
    # `buckling` read first is made alone (not through the summary): the same records
    want = json.loads(cli("curve", "hat", "--out", str(tmp_path), "--json"))["buckling_points"]
    c = plectoneme.curve("hat")
    assert c.buckling == want and c.summary["buckling_points"] == want
    assert [round(b["turns"], 3) for b in c.buckling] == [-18.854, 18.854]  # the hat's mirror-image points


def test_overrides_equal_the_cli_set(cli, tmp_path):
    args = ["--set", "conditions.force_pn=1", "--set", "sweep.turns_to=20", "--out", str(tmp_path), "--json"]
    out = json.loads(cli("curve", "fig4", *args))
    header, rows = read_cli_table(Path(out["csv"]))
    by_keywords = plectoneme.curve("fig4", conditions__force_pn=1.0, sweep__turns_to=20)
    by_dict = plectoneme.curve("fig4", overrides={"conditions.force_pn": 1.0, "sweep.turns_to": 20})
    by_text = plectoneme.curve("fig4", overrides=["conditions.force_pn=1", "sweep.turns_to=20"])
    for c in (by_keywords, by_dict, by_text):
        assert_equals_table(c, header, rows)
        assert without(c.summary, "seconds") == without(out, "seconds", "csv", "svg", "torque_svg")
    assert by_keywords.scene == by_dict.scene == by_text.scene
    assert "force_pn = 1.0" in by_keywords.scene.to_toml()


def test_solve_equals_the_cli_json(cli):
    want = json.loads(cli("solve", "default", "--turns", "25", "--json"))
    got = plectoneme.solve("default", 25)
    assert without(got, "seconds") == without(want, "seconds")
    assert got["stable"] == "plectoneme" and [b["branch"] for b in got["branches"]] == ["straight", "plectoneme"]


def test_version_is_the_cli_version(cli):
    assert cli("--version").split()[-1] == plectoneme.__version__


# --- overrides -------------------------------------------------------------------------------------------


def test_override_values_of_every_type():
    terms = ["tails", "electrostatics", "end_loop"]
    a = plectoneme.curve(turns=[25.0], model__terms=terms)  # a list
    b = plectoneme.curve(turns=[25.0], overrides={"model.terms": "tails,electrostatics,end_loop"})  # CLI text
    c = plectoneme.curve(turns=[25.0], model__terms=np.array(terms))  # a numpy array
    for x in (b, c):
        np.testing.assert_array_equal(a.extension_nm, x.extension_nm)
    assert "energy_entropy_pn_nm" not in a.columns and "energy_electrostatics_pn_nm" in a.columns
    # ints, numpy scalars and bools are TOML values; a later override of a key wins, as with --set
    d = plectoneme.curve(turns=[5.0], overrides={"dna.length_nm": 1000}, dna__length_nm=np.float64(1250.0))
    assert d.scene.to_dict()["dna"]["length_nm"] == 1250.0
    # an alternative key replaces the other (bp for nm), as --set does
    e = plectoneme.curve(turns=[5.0], dna__length_bp=4206)
    assert e.scene.to_dict()["dna"].get("length_nm") is None and e.scene.to_dict()["dna"]["length_bp"] == 4206.0
    np.testing.assert_allclose(e.relative_extension, e.extension_nm / (4206 * 0.34), rtol=1e-15)


def test_scene_overrides_accumulate():
    s = plectoneme.Scene.builtin("fig4").with_overrides(conditions__force_pn=1.0)
    assert s.overrides == ("conditions.force_pn=1.0",)
    c = plectoneme.curve(s, sweep__turns_to=20.0)
    assert c.scene.overrides == ("conditions.force_pn=1.0", "sweep.turns_to=20.0")
    assert np.all(c.force_pn == 1.0) and c.turns.max() == 20.0


# --- errors ----------------------------------------------------------------------------------------------


def test_a_bad_key_is_a_value_error_naming_it():
    with pytest.raises(ValueError) as e:
        plectoneme.curve(dna__lenght_nm=1000.0)
    assert isinstance(e.value, SceneError) and e.value.key == "dna.lenght_nm"
    assert "`dna.lenght_nm`" in str(e.value) and "`length_nm`" in str(e.value)  # the key and the valid ones
    with pytest.raises(SceneError) as e:
        plectoneme.curve(overrides={"conditionz.force_pn": 1.0})
    assert e.value.key == "conditionz.force_pn"


def test_a_bad_value_names_the_key_and_its_range_in_its_unit():
    with pytest.raises(SceneError) as e:
        plectoneme.curve(conditions__force_pn=-1.0)
    assert e.value.key == "conditions.force_pn"
    assert str(e.value) == "`conditions.force_pn` = -1 is invalid: valid range is finite and > 0 pN"
    with pytest.raises(SceneError) as e:
        plectoneme.curve(conditions__force_pn="strong")
    assert e.value.key == "conditions.force_pn" and "expected f64" in str(e.value)
    with pytest.raises(SceneError) as e:
        plectoneme.curve(model__construction="helical")
    assert e.value.key == "model.construction" and "coexistence" in str(e.value)
    with pytest.raises(SceneError) as e:
        plectoneme.curve(sweep__turns_step=0.0)
    assert e.value.key == "sweep.turns_step"
    with pytest.raises(SceneError) as e:
        plectoneme.curve(dna__length_nm=None)
    assert e.value.key == "dna.length_nm"


def test_bad_turns_name_the_argument():
    for bad in ([0.0, float("nan")], [np.inf], [[1.0, 2.0]], ["a"]):
        with pytest.raises(SceneError) as e:
            plectoneme.curve(turns=bad)
        assert e.value.key == "turns", bad
    with pytest.raises(SceneError) as e:
        plectoneme.solve("default", float("nan"))
    assert e.value.key == "turns" and "finite" in str(e.value)


def test_bad_scenes():
    with pytest.raises(SceneError) as e:
        plectoneme.curve("no_such_scene")
    assert "built-ins are default" in str(e.value)
    with pytest.raises(FileNotFoundError):
        plectoneme.curve("no/such/scene.toml")
    with pytest.raises(TypeError):
        plectoneme.curve(42)


def test_an_error_in_a_file_names_the_file_and_line(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[dna]\nlength_nm = 1000.0\nlenght = 2\n")
    with pytest.raises(SceneError) as e:
        plectoneme.Scene.from_toml(path)
    assert str(e.value).startswith(f"{path}: unknown key `dna.lenght` at line 3")
    assert e.value.key == "dna.lenght"


def test_a_solver_failure_is_a_solve_error_with_the_result():
    # 2 iterations from the generic start cannot converge at 25 turns (the minimizer needs ~20)
    hard = dict(solver__max_iterations=2, solver__start="generic")
    with pytest.raises(SolveError) as e:
        plectoneme.curve(turns=[25.0], **hard)
    assert isinstance(e.value, RuntimeError) and not isinstance(e.value, ValueError)
    assert "turns 25, F = 3 pN, plectoneme branch: solver did not converge after 2 iterations" in str(e.value)
    partial = e.value.result
    assert isinstance(partial, plectoneme.Curve) and partial.state.tolist() == ["straight"]
    assert e.value.failed == partial.failed and partial.failed[0]["branch"] == "plectoneme"
    lenient = plectoneme.curve(turns=[25.0], strict=False, **hard)
    assert lenient.summary["failed_points"] == 1
    with pytest.raises(SolveError) as e:
        plectoneme.solve("default", 25.0, solver__max_iterations=1, **{"solver__start": "generic"})
    assert e.value.result["failed_points"] == 1 and e.value.result["stable"] == "straight"


# --- arrays ----------------------------------------------------------------------------------------------


def test_dtypes_and_shapes():
    c = plectoneme.curve()
    n = len(c)
    assert n == c.summary["points"] == 257
    for name in c.columns:
        a = c[name]
        assert isinstance(a, np.ndarray) and a.shape == (n,), name
        if name in BOOL_COLUMNS:
            assert a.dtype == np.bool_, name
        elif name in TEXT_COLUMNS:
            assert a.dtype.kind == "U", name
        else:
            assert a.dtype == np.float64, name
        assert getattr(c, name) is a
    straight = c.state == "straight"
    assert straight.sum() == c.summary["straight_points"] == 161
    # NaN marks exactly the empty cells: no helix on the straight branch, nothing else
    assert np.array_equal(np.isnan(c.radius_nm), straight)
    for name in set(c.columns) - FLOAT_COLUMNS_WITH_GAPS - BOOL_COLUMNS - TEXT_COLUMNS:
        if not name.startswith("energy_"):
            assert np.all(np.isfinite(c[name])), name
    # the energy columns sum to G (the table's contract)
    energies = np.nansum([c[n] for n in c.columns if n.startswith("energy_")], axis=0)
    np.testing.assert_allclose(energies, c.free_energy_pn_nm, rtol=1e-12, atol=1e-9)  # a sum of ~6 terms
    assert c.stable.sum() == len(np.unique(c.turns))  # one stable state per turn
    with pytest.raises(AttributeError, match="its columns are turns, state"):
        c.energy_plectoneme_twist_pn_nm
    assert list(c.to_dict()) == list(c.columns)


def test_turns_arrays():
    c = plectoneme.curve()
    t = np.array([30.0, 0.0, 10.25, 17.0, 25.0])
    d = plectoneme.curve(turns=t)
    assert d.summary["sweep_values"] == 5
    assert np.all(np.diff(d.turns) >= 0)  # computed and returned in ascending order
    assert np.array_equal(np.unique(d.turns), np.sort(t))
    for state in ("straight", "plectoneme"):
        for x in t:
            a, b = (c.turns == x) & (c.state == state), (d.turns == x) & (d.state == state)
            assert a.sum() == b.sum()
            for name in ("extension_nm", "torque_pn_nm", "free_energy_pn_nm", "slope_nm_per_turn"):
                # the same equilibrium from another grid: it differs only through the closed-form branch's
                # phase (Lp interpolated between the grid's samples) and the solver's start, each converged to
                # the solver's tolerance (1e-11); seen ≤ 2e-13 nm/turn
                np.testing.assert_allclose(d[name][b], c[name][a], rtol=1e-9, atol=1e-9, err_msg=name)
    one = plectoneme.curve(turns=25)  # a scalar is one value
    assert one.turns.tolist() == [25.0, 25.0]
    empty = plectoneme.curve(turns=[])
    assert len(empty) == 0 and empty.buckling == [] and empty.extension_nm.dtype == np.float64
    # a force-sweep scene with turns= is a turns sweep at its conditions.force_pn
    f = plectoneme.curve("force_extension", turns=[0.0, 10.0])
    assert f.axis == "turns" and np.all(f.force_pn == 3.0)


def test_a_force_sweep():
    c = plectoneme.curve("force_extension")
    assert c.axis == "force" and c.scene.axis == "force"
    assert len(c) == c.scene.sweep_values == 100 and np.all(np.diff(c.force_pn) > 0)
    assert np.all(np.diff(c.extension_nm) > 0)  # a worm-like chain extends with the force


# --- scenes ----------------------------------------------------------------------------------------------


def test_scenes():
    names = plectoneme.scenes()
    assert {"default", "hat", "fig4_forces", "force_extension"} <= set(names)
    assert all(about for about in names.values())
    for name in names:
        assert plectoneme.Scene.builtin(name).name == name


def test_scene_files_round_trip(tmp_path):
    s = plectoneme.Scene.builtin("default").with_overrides(conditions__force_pn=2.0)
    path = tmp_path / "my_run.toml"
    path.write_text(s.to_toml())
    from_file = plectoneme.Scene.from_toml(path)
    assert from_file == s and from_file.to_dict()["conditions"]["force_pn"] == 2.0
    a = plectoneme.curve(path, turns=[20.0])
    b = plectoneme.curve(str(path), turns=[20.0])
    c = plectoneme.curve(s, turns=[20.0])
    np.testing.assert_array_equal(a.extension_nm, c.extension_nm)
    np.testing.assert_array_equal(b.extension_nm, c.extension_nm)
    # a file without `name` is named by its stem
    (tmp_path / "unnamed.toml").write_text("[conditions]\nforce_pn = 2.0\n")
    assert plectoneme.Scene.from_toml(tmp_path / "unnamed.toml").name == "unnamed"
    assert plectoneme.curve(tmp_path / "unnamed.toml", turns=[1.0]).summary["scene"] == "unnamed"
    assert plectoneme.Scene.from_toml_str("[conditions]\nforce_pn = 2.0\n").name is None


def test_families():
    members = plectoneme.family("fig4_forces", sweep__turns_to=20)
    assert [m.value for m in members] == [1.0, 2.0, 3.0]
    for m in members:
        # each member is exactly the single scene with that value
        single = plectoneme.curve("fig4_forces", sweep__turns_to=20, conditions__force_pn=m.value, family__key="")
        for name in single.columns:
            np.testing.assert_array_equal(m[name], single[name], err_msg=name)
        assert m.scene == single.scene
    with pytest.raises(SceneError) as e:
        plectoneme.curve("fig4_forces")
    assert e.value.key == "family.key" and "plectoneme.family()" in str(e.value)
    with pytest.raises(SceneError):
        plectoneme.family("default")
    with pytest.raises(SceneError) as e:
        plectoneme.solve("fig4_forces", 10.0)
    assert e.value.key == "family.key"


# --- the GIL, pandas, the example ------------------------------------------------------------------------


def test_the_gil_is_released_while_computing():
    # while another thread computes, this one keeps running Python: with the GIL held for the whole native
    # call it could not run between the call's start and its end. The curve must compute for at least 50 ms to
    # tell: its points are multiplied by 4 until it does (4001 points take about 50 ms on the 2-core machine, a
    # time that moves with the machine's load)
    points = 4001
    while True:
        result = {}

        def work():
            result["curve"] = plectoneme.curve(turns=np.linspace(0.0, 40.0, points), solver__verify="every")

        ticks = 0
        worker = threading.Thread(target=work)
        worker.start()
        t0 = time.perf_counter()
        while worker.is_alive():
            ticks += 1
            time.sleep(0.001)
        elapsed = time.perf_counter() - t0
        seconds = result["curve"].summary["seconds"]
        if seconds > 0.05:
            break
        assert points < 300_000, f"{points} points took {seconds} s: too short to tell"
        points *= 4
    # ≥ 1 tick per 10 ms of computing (one per ms when this thread gets a core): the GIL was free
    assert ticks >= seconds / 0.01, f"{ticks} ticks in {elapsed:.3f} s while computing for {seconds:.3f} s"


def test_to_pandas():
    pandas = pytest.importorskip("pandas")
    c = plectoneme.curve()
    df = c.to_pandas()
    assert isinstance(df, pandas.DataFrame) and list(df.columns) == list(c.columns) and len(df) == len(c)
    np.testing.assert_array_equal(df["extension_nm"].to_numpy(), c.extension_nm)
    assert df["stable"].dtype == bool


def test_to_pandas_without_pandas(monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)  # `import pandas` now raises ImportError
    with pytest.raises(ImportError, match="needs pandas, which is not installed: pip install pandas"):
        plectoneme.curve(turns=[1.0]).to_pandas()


def test_the_notebook_example_runs():
    script = ROOT / "python" / "examples" / "notebook.py"
    env = {k: v for k, v in os.environ.items() if k != "PLECTONEME_PLOT"}
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300, env=env)
    assert done.returncode == 0, done.stderr
    assert "buckling at 18.854 turns" in done.stdout and "SceneError (key conditions.force_pn)" in done.stdout


def test_public_api_is_documented():
    for obj in (plectoneme, plectoneme.curve, plectoneme.family, plectoneme.solve, plectoneme.scenes,
                plectoneme.Scene, plectoneme.Scene.from_toml, plectoneme.Curve, plectoneme.Curve.to_pandas,
                plectoneme.SceneError, plectoneme.SolveError):
        assert obj.__doc__ and len(obj.__doc__) > 40, obj
    package = Path(plectoneme.__file__).parent
    assert (package / "py.typed").is_file() and (package / "_plectoneme.pyi").is_file()


# --- fit -------------------------------------------------------------------------------------------------


FIT_DATA = str(ROOT / "tests" / "data" / "fit_kb150_kt380.csv")
FIT_KEYS = ["dna.bend_modulus_pn_nm2", "dna.twist_modulus_pn_nm2"]


def test_fit_equals_the_cli_json(cli, tmp_path):
    want = json.loads(cli("fit", "default", "--data", FIT_DATA, "--free", ",".join(FIT_KEYS), "--json",
                          "--out", str(tmp_path)))
    got = plectoneme.fit("default", FIT_DATA, FIT_KEYS)
    files = {"seconds", "csv", "curve_csv", "svg", "residuals_svg", "data"}
    assert {k: v for k, v in got.items() if k not in files} == {k: v for k, v in want.items() if k not in files}
    # the synthetic data's truth (Kb = 150, Kt = 380) within 2 standard errors
    for key, truth in zip(FIT_KEYS, [150.0, 380.0]):
        p = got["parameters"][key]
        assert abs(p["value"] - truth) <= 2 * p["std_error"], (key, p)


def test_fit_bad_input_names_it():
    with pytest.raises(plectoneme.SceneError) as e:
        plectoneme.fit("default", FIT_DATA, ["name"])
    assert e.value.key == "free"
    with pytest.raises(plectoneme.SceneError) as e:
        plectoneme.fit("default", "no/such/file.csv", FIT_KEYS)
    assert e.value.key == "data"


def test_the_ensemble_curve_equals_the_cli_table(cli, tmp_path):
    # `[model] ensemble = true` from Python: the same table (its five ensemble columns included, bit-identical:
    # the points are computed independently and returned in sweep order) and the same summary as the command line
    out = json.loads(cli("curve", "--set", "model.ensemble=true", "--out", str(tmp_path), "--json"))
    header, rows = read_cli_table(Path(out["csv"]))
    assert "p_plectoneme" in header and "extension_std_nm" in header
    c = plectoneme.curve(model__ensemble=True)
    worst = assert_equals_table(c, header, rows)
    assert worst == 0.0, f"largest relative difference {worst:e}: expected bit-identical numbers"
    paths = ("seconds", "csv", "svg", "torque_svg", "probability_svg")
    assert without(c.summary, "seconds") == without(out, *paths)
    t = c.summary["ensemble"]["transitions"][0]
    assert t["hopping_window_turns"][0] < t["turns_at_half"] < t["hopping_window_turns"][1]
    assert t["jump_nm"] == pytest.approx(58.87, abs=0.01)  # the README's figure
