"""Do contacts put energy in?  The disc impact of unittest/python/test_impact.py over a sweep
(issue 11, "contacts create energy").

The scene is the test's (plane strain, a bonded granite disc of radius 5 mm striking a free
bonded plate, fix gpd/damage and fix gpd/friction mu_k 0.5 with bodies, thermo at every step),
run at 50 m/s for time step factors 0.40-0.90 and at 500 and 2000 m/s for 0.45, 0.68, 0.85: 19
impacts, about a second each.  Brittle fracture amplifies round-off, so one impact is one
sample of a chaotic process: a change of the contact model is judged on the whole sweep, not
on the test's few cases.  Reported per impact, in % of the initial kinetic energy ke0:

* contact work: the largest rise over any 10 steps of W_c (fix gpd/friction output 4, the
  work of the contact forces on the particles, theory eq. 27b); target <= 1 %;
* account: the same for pe + ke - W_c + E_rel (E_rel: fix gpd/damage output 5); target <= 1 %;
* break spike: the largest energy that breaks put into the particles in one step (the largest
  one-step fall of E_rel; up to 65 % of ke0 while a free fragment could regain a stress,
  doc/decisions.rst "A free fragment stays one");
* the bonds broken at the end.

    .venv/bin/python bench/impact_energy/run.py [--plugin-dir DIR] [--tag NAME]

--plugin-dir runs another build of the plugin (a folder with gpdplugin.so and a potentials
link, as GPD_PLUGIN_DIR); the tag names the results (results_<tag>.json/.md next to this
script; default: results.json/.md).  About 20 s on one core.
"""

import argparse
import json
import pathlib
import sys
import tempfile

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "bench"))
sys.path.insert(0, str(ROOT / "unittest" / "python"))
import benchlib  # noqa: E402
import gpdtest  # noqa: E402
import test_impact  # noqa: E402   the scene, in one place

CASES = [(50, f) for f in (0.40, 0.45, 0.50, 0.51, 0.55, 0.60, 0.65, 0.68, 0.70, 0.75, 0.80, 0.85, 0.90)] + \
        [(v, f) for v in (500, 2000) for f in (0.45, 0.68, 0.85)]


def impact(workdir, v, dtf, env):
    path = workdir / f"impact_{v}_{dtf}"
    path.mkdir()
    (path / "in.impact").write_text(gpdtest.plugin_header()
                                    + test_impact.INPUT.replace("@ROCK@", str(gpdtest.ROCK_FILE)))
    res = gpdtest.run_lmp("in.impact", path, timeout=600, env=env,
                          variables={"v": v, "dtf": dtf, "steps": int(1800 * 0.85 / dtf)})
    if res.returncode != 0:
        raise RuntimeError(f"impact {v} m/s, dt factor {dtf} failed:\n{res.stdout[-2000:]}{res.stderr[-2000:]}")
    d = test_impact.energy_rows(gpdtest.log_text(path / "log.lammps"))
    ke0 = d[0, 2]
    return dict(v=v, dtf=dtf, contact_work=100 * float(test_impact.largest_rise(d[:, 3], ke0)),
                account=100 * float(test_impact.largest_rise(d[:, 4], ke0)),
                break_spike=100 * test_impact.break_spike(d),
                contact_work_total=float(d[-1, 3] / ke0), breaks=int(d[-1, 7] + d[-1, 8]))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--plugin-dir", help="folder with the gpdplugin.so to run (GPD_PLUGIN_DIR)")
    ap.add_argument("--tag", default="", help="suffix of the result files")
    args = ap.parse_args()
    if args.plugin_dir and not (pathlib.Path(args.plugin_dir) / "gpdplugin.so").is_file():
        ap.error(f"--plugin-dir {args.plugin_dir}: no gpdplugin.so there; give the folder of a built plugin "
                 "(e.g. a CMake build directory with a 'potentials' link)")
    env = {"GPD_PLUGIN_DIR": str(pathlib.Path(args.plugin_dir).resolve())} if args.plugin_dir else {}
    info = benchlib.machine_info()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for v, dtf in CASES:
            r = impact(pathlib.Path(tmp), v, dtf, env)
            rows.append(r)
            print(f"{v:5d} m/s dt factor {dtf:.2f}: contact work {r['contact_work']:6.3f} %, account "
                  f"{r['account']:6.3f} %, break spike {r['break_spike']:7.3f} %, {r['breaks']} bonds broken", flush=True)
    over_c = [r for r in rows if r["contact_work"] > 1.0]
    over_a = [r for r in rows if r["account"] > 1.0]
    summary = (f"contact work above 1 % in {len(over_c)} of {len(rows)} impacts (largest "
               f"{max(r['contact_work'] for r in rows):.2f} %); account above 1 % in {len(over_a)} (largest "
               f"{max(r['account'] for r in rows):.2f} %); largest break spike "
               f"{max(r['break_spike'] for r in rows):.1f} % of ke0")
    print(summary)
    suffix = f"_{args.tag}" if args.tag else ""
    (HERE / f"results{suffix}.json").write_text(json.dumps(dict(machine=info, plugin_dir=bool(args.plugin_dir),
                                                                rows=rows, summary=summary), indent=1))
    lines = [f"# Disc impact sweep ({info['date']}, commit {info.get('git_commit', '?')}"
             f"{', src modified' if info.get('git_dirty_src') else ''}{', other plugin' if args.plugin_dir else ''})", "",
             "Largest rise over any 10 steps, % of the initial kinetic energy; break spike: the largest "
             "energy breaks put into the particles in one step, % of ke0.", "",
             "| v m/s | dt factor | contact work % | account % | break spike % | W_c / ke0 at the end | bonds broken |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['v']} | {r['dtf']:.2f} | {r['contact_work']:.3f} | {r['account']:.3f} | "
                     f"{r['break_spike']:.2f} | {r['contact_work_total']:.3f} | {r['breaks']} |")
    lines += ["", summary, ""]
    (HERE / f"results{suffix}.md").write_text("\n".join(lines))


if __name__ == "__main__":
    main()
