"""perturb=suite (sim2d3d.sweep.suite) and the robustness table (sim2d3d.sweep.robustness): the plan's
episodes, its errors, resume, the table's numbers against an independent computation, and a real tiny
sweep writing robustness.csv / robustness.png / the summary.md section / the HTML report's section."""

import csv
import json
import math

import numpy as np
import pytest
from scipy import stats as sps

from sim2d3d.config import ConfigError
from sim2d3d.perturb.levels import AXES, MAX_LEVEL
from sim2d3d.perturb.registry import implemented
from sim2d3d.results import EpisodeResult, Geometry2D
from sim2d3d.results.record import EXPERT_PLAN
from sim2d3d.sweep import suite as suite_mod
from sim2d3d.sweep.config import episode_key, make_plan
from sim2d3d.sweep.records import ALL
from sim2d3d.sweep.robustness import axis_summary, robustness_rows

SMALL = ["render.width=160", "render.height=120"]
VOLATILE = ("timings_s", "run")


def _plan(*args):
    return make_plan(["scenes=[wipe_table,press_button]", "seeds=0:4", *SMALL, *args])


def _perturb_overrides(spec):
    return [o for o in spec.overrides if o.startswith("perturb.")]


# ---- the plan -------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("axes", [None, ("camera", "sensor")])
def test_the_suite_plan_is_level_0_once_plus_every_axis_and_level(axes, monkeypatch):
    if axes is not None:  # as if two axes were implemented (the plan does not build episodes)
        monkeypatch.setattr(suite_mod, "implemented", lambda: axes)
    axes = axes or implemented()
    plan = _plan("perturb=suite", "policy=[expert,oracle]")
    per = 1 + MAX_LEVEL * len(axes)
    assert len(plan.specs) == 2 * 4 * 2 * per  # scenes x seeds x policies x (1 + 3 x axes)
    assert plan.swept_keys == ("perturb", "policy.name")
    assert len({s.key for s in plan.specs}) == len(plan.specs)
    for s in plan.specs:
        value = dict(s.swept)["perturb"]
        assert s.key == episode_key(s.scene, s.seed, s.swept)
        assert f"/perturb={value}/policy.name=" in s.key
        if value == "none":
            assert _perturb_overrides(s) == []
        else:
            axis, level = value.split(":")
            assert _perturb_overrides(s) == [f"perturb.{axis}={level}"]  # one axis at a time, never a product
    for scene in ("wipe_table", "press_button"):
        for pol in ("expert", "oracle"):
            mine = [s for s in plan.specs if s.scene == scene and dict(s.swept)["policy.name"] == pol]
            assert sorted(dict(s.swept)["perturb"] for s in mine) == sorted(
                v for v in suite_mod.suite_values(axes) for _ in range(4))
            assert sum(dict(s.swept)["perturb"] == "none" for s in mine) == 4  # level 0 once per seed


def test_a_subset_is_a_sub_plan_with_the_same_keys_and_base():
    full, sub = _plan("perturb=suite"), _plan(f"perturb=suite:{implemented()[-1]}")
    assert {s.key for s in sub.specs} <= {s.key for s in full.specs}
    assert sub.base_hash == full.base_hash  # a folder swept with a subset resumes with the whole suite
    assert "sensor" not in json.dumps(full.base_config.get("perturb", {}))


def test_one_axis_list_sweeps_through_the_ordinary_list_sweep():
    plan = _plan("perturb.sensor=[0,1,2,3]")
    assert plan.swept_keys == ("perturb.sensor",) and len(plan.specs) == 2 * 4 * 4
    assert {s.key.split("/")[-1] for s in plan.specs} == {f"perturb.sensor={k}" for k in range(4)}


def test_a_level_subset_is_level_0_plus_those_levels_under_the_whole_suites_keys():
    full = _plan("perturb=suite")
    top = _plan("perturb=suite@3")
    some = _plan(f"perturb=suite:{implemented()[0]}@2,1,2")
    assert top.base_hash == full.base_hash == some.base_hash  # resumes as (and into) the whole suite
    assert {s.key for s in top.specs} <= {s.key for s in full.specs}
    values = sorted({dict(s.swept)["perturb"] for s in top.specs})
    assert values == sorted(["none"] + [f"{a}:3" for a in implemented()])
    assert len(top.specs) == 2 * 4 * (1 + len(implemented()))
    assert sorted({dict(s.swept)["perturb"] for s in some.specs}) == sorted(
        ["none", f"{implemented()[0]}:1", f"{implemented()[0]}:2"])


@pytest.mark.parametrize("arg, says", [
    ("perturb=suite@", "levels after @ are integers in 1..3"),
    ("perturb=suite@0", "(level 0 is always run), got '0'"),
    ("perturb=suite@4", "levels after @ are integers in 1..3"),
    ("perturb=suite:sensor@x", "levels after @ are integers"),
    ("perturb=sute", "not a valid form; use perturb=suite"),
    ("perturb=3", "perturb.<axis>=[0,1,2,3]"),
    ("perturb=suite:", "an empty axis name"),
    ("perturb=suite:sensor,,", "an empty axis name"),
    ("perturb=suite:colour", "'colour' is not an axis (axes: " + ", ".join(AXES)),
])
def test_any_other_perturb_value_is_a_one_line_error(arg, says):
    with pytest.raises(ConfigError) as e:
        _plan(arg)
    assert says in str(e.value) and "\n" not in str(e.value)


def test_an_axis_not_implemented_and_a_level_beside_the_suite_are_errors():
    missing = [a for a in AXES if a not in implemented()]
    if missing:
        with pytest.raises(ConfigError, match=f"axis '{missing[0]}' is not implemented"):
            _plan(f"perturb=suite:{missing[0]}")
    with pytest.raises(ConfigError, match=r"sets every axis's level itself; leave out perturb.sensor=\[1,2\]"):
        _plan("perturb=suite", "perturb.sensor=[1,2]")


# ---- the table on synthetic records ---------------------------------------------------------------------------

def _record(scene, seed, value, success, dfd, policy="oracle", spelling="suite"):
    cond = suite_mod.condition_of(value)
    sweep = {"policy.name": policy}
    if spelling == "suite":
        sweep["perturb"] = value
    else:
        sweep[f"perturb.{spelling}"] = cond.level
    pert = [{"axis": cond.axis, "level": cond.level, "values": {"u": 0.5}}] if cond.axis else []
    answered = policy != "expert"
    metrics = {"iou": max(0.0, 1 - dfd / 100), "dfd": dfd, "hd": 2 * dfd, "rmse": dfd / 2, "endpoint": dfd / 3}
    return EpisodeResult(scene, seed, success=bool(success), metrics=metrics if answered else {},
                         prediction=Geometry2D([0, 0, 10, 10], [[0, 0], [5, 5]]) if answered else None,
                         image_size=(640, 480), flags=() if answered else (EXPERT_PLAN,), perturbation=pert,
                         key=episode_key(scene, seed, tuple(sorted(sweep.items()))), sweep=sweep)


def _synthetic(spelling="suite"):
    """Scene a: level 1 as level 0, level 2 and 3 fail where level 0 succeeded on 9 then 14 of 20 seeds;
    scene b: no level changes anything. Random DFDs growing with the level; an expert setting as well."""
    rng = np.random.default_rng(7)
    recs = []
    for scene in ("a", "b"):
        base = rng.random(20) < 0.85
        for lvl in range(MAX_LEVEL + 1):
            succ = base.copy()
            if scene == "a" and lvl >= 2:
                succ[np.flatnonzero(base)[: 9 if lvl == 2 else 14]] = False
                succ[np.flatnonzero(~base)[:1]] = True  # one discordant pair the other way
            value = "none" if lvl == 0 else f"sensor:{lvl}"
            for seed in range(20):
                dfd = float(20 + 5 * lvl + 10 * rng.random())
                for pol in ("oracle", "expert"):
                    recs.append(_record(scene, seed, value, succ[seed], dfd, pol, spelling))
    return recs


def _wilson(k, n, z=1.959963984540054):
    p = k / n
    c = (p + z * z / (2 * n)) / (1 + z * z / n)
    h = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return c - h, c + h


def _pick(recs, scene, value, policy):
    """{(scene, seed): record} of one condition and policy, in one scene or all (ALL)."""
    return {(r.scene, r.seed): r for r in recs if scene in (ALL, r.scene) and r.sweep["perturb"] == value
            and r.sweep["policy.name"] == policy}


def test_the_table_agrees_with_an_independent_computation():
    recs = _synthetic()
    rows = robustness_rows(recs, ("perturb", "policy.name"), n_boot=500)
    assert len(rows) == 2 * 3 * (1 + MAX_LEVEL)  # policies x (a, b, all) x levels
    for r in rows:
        pol, value = r["policy.name"], "none" if r["level"] == 0 else f"{r['axis']}:{r['level']}"
        this, base = _pick(recs, r["scene"], value, pol), _pick(recs, r["scene"], "none", pol)
        ids = sorted(this)
        s = np.array([this[i].success for i in ids], float)
        s0 = np.array([base[i].success for i in ids], float)
        assert r["episodes"] == len(ids) == (40 if r["scene"] == ALL else 20)
        assert r["successes"] == s.sum()
        assert (r["success_ci_low"], r["success_ci_high"]) == pytest.approx(_wilson(int(s.sum()), len(s)), abs=1e-12)
        if pol == "expert":
            assert all(r[f"{m}_mean"] is None for m in ("iou", "dfd", "hd", "rmse"))
        else:
            assert r["dfd_mean"] == pytest.approx(np.mean([this[i].metrics["dfd"] for i in ids]))
        if r["level"] == 0:
            assert "diff" not in r
            continue
        b, c = int(((s == 1) & (s0 == 0)).sum()), int(((s == 0) & (s0 == 1)).sum())
        p = sps.binomtest(b, b + c, 0.5).pvalue if b + c else 1.0
        assert (r["mcnemar_b"], r["mcnemar_c"]) == (b, c) and r["mcnemar_p"] == pytest.approx(p, rel=1e-9)
        assert r["diff"] == pytest.approx(s.mean() - s0.mean())
        assert r["diff_ci_low"] <= r["diff"] + 1e-12 and r["diff"] - 1e-12 <= r["diff_ci_high"]
        assert r["drop"] == (p < 0.05 and s.mean() < s0.mean())
        if pol == "oracle":
            for m in ("iou", "dfd", "hd", "rmse"):
                change = np.mean([this[i].metrics[m] - base[i].metrics[m] for i in ids])
                assert r[f"{m}_change"] == pytest.approx(change)
    again = robustness_rows(recs, ("perturb", "policy.name"), n_boot=500)
    assert again == rows  # seeded bootstrap


def test_the_axis_line_names_the_lowest_significant_level():
    rows = robustness_rows(_synthetic(), ("perturb", "policy.name"), n_boot=200)
    lines = {ln["policy.name"]: ln for ln in axis_summary(rows, ("policy.name",))}
    a2 = next(r for r in rows if (r["scene"], r["level"], r["policy.name"]) == ("a", 2, "oracle"))
    assert (a2["mcnemar_b"], a2["mcnemar_c"], a2["drop"]) == (1, 9, True)
    # independent: scene a's level 2 has 9 lost and 1 won discordant pairs; scene b none
    assert sps.binomtest(1, 10, 0.5).pvalue < 0.05 and sps.binomtest(9, 10, 0.5).pvalue < 0.05
    for pol in ("oracle", "expert"):
        ln = lines[pol]
        assert ln["axis"] == "sensor" and ln["levels"] == MAX_LEVEL
        assert ln["first_drop_level"] == 2 and ln["scenes_dropping"] == "a@2"
    flat = [r if r.scene == "b" else r.replace(success=True) for r in _synthetic()]
    assert {ln["first_drop_level"] for ln in axis_summary(robustness_rows(flat, ("perturb", "policy.name"), 100),
                                                          ("policy.name",))} == {"none"}


def test_the_one_axis_spelling_and_unpaired_seeds():
    suite_rows = robustness_rows(_synthetic(), ("perturb", "policy.name"), n_boot=200)
    listed = robustness_rows(_synthetic("sensor"), ("perturb.sensor", "policy.name"), n_boot=200)
    assert listed == suite_rows  # read from the records' perturbation, not from the key's spelling
    recs = [r for r in _synthetic() if not (r.scene == "a" and r.seed < 3 and r.sweep["perturb"] == "none")]
    rows = robustness_rows(recs, ("perturb", "policy.name"), n_boot=100)
    a1 = next(r for r in rows if (r["scene"], r["level"], r["policy.name"]) == ("a", 1, "oracle"))
    assert (a1["episodes"], a1["unpaired"]) == (17, 3)
    assert robustness_rows(_synthetic(), ("policy.name",)) == []  # perturbations not swept: no table


def test_an_impossible_draw_is_left_out_and_counted():
    """A record whose axis found no possible draw (camera `in_view` false, robot_init `excluded` true) is
    not an episode of its condition: it leaves the table and is counted in `excluded`."""
    recs = _synthetic()
    marked = 0
    for r in recs:
        if r.scene == "a" and r.sweep["perturb"] == "sensor:2" and r.seed < 4:
            r.perturbation[0]["values"]["in_view" if r.seed % 2 else "excluded"] = r.seed % 2 == 0
            marked += 1
    rows = robustness_rows(recs, ("perturb", "policy.name"), n_boot=100)
    a2 = next(r for r in rows if (r["scene"], r["level"], r["policy.name"]) == ("a", 2, "oracle"))
    assert (a2["episodes"], a2["excluded"]) == (16, 4) and marked == 8
    pooled = next(r for r in rows if (r["scene"], r["level"], r["policy.name"]) == (ALL, 2, "oracle"))
    assert (pooled["episodes"], pooled["excluded"]) == (36, 4)
    a3 = next(r for r in rows if (r["scene"], r["level"], r["policy.name"]) == ("a", 3, "oracle"))
    assert a3["excluded"] == 0


# ---- a real tiny sweep ----------------------------------------------------------------------------------------

def _args(out, *more, suite="perturb=suite"):
    return [suite, "scenes=press_button", "seeds=0:2", "policy=[expert,oracle]", "workers=1",
            "sample_images=0", "progress=false", f"out={out}", *SMALL, *more]


def _stable(out) -> dict:
    recs = {}
    for line in (out / "episodes.jsonl").read_text().splitlines():
        d = json.loads(line)
        recs[d["key"]] = {k: v for k, v in d.items() if k not in VOLATILE}
    return recs


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    from sim2d3d.sweep import run_sweep

    out = tmp_path_factory.mktemp("suite") / "sw"
    res = run_sweep(_args(out, "report=true"), log=lambda m: None)
    assert res.ran == 2 * 2 * (1 + MAX_LEVEL * len(implemented()))
    return out


def test_the_sweep_writes_the_table_the_plot_and_the_sections(tiny):
    with open(tiny / "robustness.csv") as f:
        rows = list(csv.DictReader(f))
    n_axes = len(implemented())
    assert len(rows) == 2 * (1 + MAX_LEVEL * n_axes)  # policies x (level 0 + axes x levels), one scene
    assert {(r["axis"], r["level"]) for r in rows} == {("none", "0")} | {
        (a, str(k)) for a in implemented() for k in range(1, MAX_LEVEL + 1)}
    assert all(r["episodes"] == "2" and r["unpaired"] == "0" for r in rows)
    with open(tiny / "robustness_axes.csv") as f:
        assert len(list(csv.DictReader(f))) == 2 * n_axes
    from PIL import Image

    img = np.asarray(Image.open(tiny / "robustness.png").convert("L"))
    assert img.shape[0] > 200 and img.std() > 10
    md = (tiny / "summary.md").read_text()
    assert "## Robustness to perturbations" in md and "![robustness.png](robustness.png)" in md
    assert "- **sensor** [policy.name=oracle]: " in md
    page = (tiny / "report" / "report.html").read_text()
    assert page.count('id="robustness"') == 1 and 'data-name="robustness.csv"' in page
    assert page.index('data-name="robustness.csv"') < page.index('data-name="summary.csv"')


def test_level_0_is_the_plain_episode_and_the_sweep_resumes(tiny, tmp_path):
    from sim2d3d.sweep import run_sweep

    plain = tmp_path / "plain"
    run_sweep(["scenes=press_button", "seeds=0:2", "policy=[expert,oracle]", "workers=1", "sample_images=0",
               "progress=false", f"out={plain}", *SMALL], log=lambda m: None)
    suite = _stable(tiny)
    drop = ("key", "sweep", "config_hash")
    assert len(_stable(plain)) == 4
    for key, rec in _stable(plain).items():
        scene, seed, pol = key.split("/")
        mine = suite[f"{scene}/{seed}/perturb=none/{pol}"]
        assert {k: v for k, v in mine.items() if k not in drop} == {k: v for k, v in rec.items() if k not in drop}
    # resume: three episodes lost from the file are run again, the rest skipped; the same command once more: none
    out = tmp_path / "resume"
    out.mkdir()
    lines = (tiny / "episodes.jsonl").read_text().splitlines()
    (out / "episodes.jsonl").write_text("\n".join(lines[3:]) + "\n")
    (out / "sweep.json").write_text((tiny / "sweep.json").read_text())
    res = run_sweep(_args(out, "plots=false"), log=lambda m: None)
    assert (res.ran, res.skipped) == (3, len(lines) - 3)
    assert _stable(out) == suite
    res = run_sweep(_args(out, "plots=false", suite=f"perturb=suite:{implemented()[0]}"), log=lambda m: None)
    assert res.ran == 0  # a subset of the suite: every episode already there


def test_any_axis_and_a_product_of_two_axes(tmp_path):
    """Axes the table was not written for by name (camera), and a cartesian sweep of two axes' lists:
    the product's rows are named camera+sensor, left out of the per-axis lines and of the plot."""
    from sim2d3d.sweep.robustness_table import write_robustness

    rng = np.random.default_rng(3)
    recs = []
    for seed in range(12):
        for cam in range(2):
            for sen in range(2):
                pert = [{"axis": a, "level": k, "values": {}} for a, k in (("camera", cam), ("sensor", sen)) if k]
                sweep = {"perturb.camera": cam, "perturb.sensor": sen}
                recs.append(EpisodeResult("a", seed, success=bool(rng.random() < 0.7), perturbation=pert, sweep=sweep,
                                          key=episode_key("a", seed, tuple(sweep.items()))))
    keys = ("perturb.camera", "perturb.sensor")
    rows = robustness_rows(recs, keys, n_boot=100)
    assert [(r["axis"], r["level"]) for r in rows] == [("none", 0), ("camera", 1), ("sensor", 1),
                                                       ("camera+sensor", "1+1")]
    assert [ln["axis"] for ln in axis_summary(rows, ())] == ["camera", "sensor"]
    part = write_robustness(tmp_path, recs, keys)
    assert {p.name for p in part.paths.values()} == {"robustness.csv", "robustness_axes.csv", "robustness.png"}
    with open(tmp_path / "robustness.csv") as f:
        assert [r["axis"] for r in csv.DictReader(f)] == ["none", "camera", "sensor", "camera+sensor"]
