"""`dronesim sweep`: expansion, GNU parallel runs, resume, failures, Slurm, and bad input.

Run from ctest (DRONESIM_BIN names the executable); each test works in its own temporary folder.
"""
import csv
import glob
import json
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BIN = os.environ.get("DRONESIM_BIN", str(ROOT / "build" / "dronesim"))
SCENE = str(ROOT / "tests" / "scenes" / "sweep_small.yaml")
# 3 gains x 2 winds x 2 seeds = 12 variants.
GRID = [
    "--set", "drones[q].controller.gains.kp=[[8,8,8],[12,12,12],[16,16,16]]",
    "--set", "world.wind.velocity=[[0,0,0],[1.5,0,0]]",
    "--seeds", "1..2",
]
METRICS = ["final_error_m", "rms_error_m", "max_error_m", "overshoot_pct", "rise_time_s",
           "settling_time_s", "steady_state_error_m", "crashed", "collisions"]


def dronesim(*args, **kw):
    return subprocess.run([BIN, *args], capture_output=True, text=True, timeout=600, **kw)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def joblog(path):
    """(seq, exitval) of every line of a GNU parallel joblog, in order."""
    rows = []
    for line in Path(path).read_text().splitlines()[1:]:
        cols = line.split("\t")
        rows.append((int(cols[0]), int(cols[6])))
    return rows


def same_value(cell, value):
    if value is None:
        return cell == ""
    if isinstance(value, bool):
        return cell == ("1" if value else "0")
    return float(cell) == value  # exact: both are the shortest round-trip form of one double


def test_grid_rows_equal_the_variants_run_alone(tmp_path):
    out = tmp_path / "sweep"
    r = dronesim("sweep", SCENE, *GRID, "--out", str(out), "--jobs", "2")
    assert r.returncode == 0, r.stderr
    assert "12/12 done, 0 failed" in r.stderr
    variants = sorted((out / "variants").glob("*.yaml"))
    assert [v.name for v in variants] == [f"{i:04d}.yaml" for i in range(12)]
    assert len((out / "jobs.txt").read_text().splitlines()) == 12
    assert sorted(seq for seq, _ in joblog(out / "joblog.txt")) == list(range(1, 13))
    # Each variant says what it was given.
    text = (out / "variants" / "0005.yaml").read_text()
    assert "drones[q].controller.gains.kp = [12, 12, 12]" in text and "seed = 2" in text
    rows = read_csv(out / "sweep.csv")
    assert len(rows) == 12
    assert [r["drones[q].controller.gains.kp"] for r in rows[::4]] == ["[8, 8, 8]", "[12, 12, 12]", "[16, 16, 16]"]
    assert [r["seed"] for r in rows[:4]] == ["1", "2", "1", "2"]
    for row, variant in zip(rows, variants):
        assert row["status"] == "ok", row["error"]
        alone = tmp_path / "alone" / variant.stem
        r = dronesim("run", str(variant), "--out", str(alone))
        assert r.returncode == 0, r.stderr
        summary = json.loads((alone / "summary.json").read_text())
        assert summary["seed"] == int(row["seed"])
        for drone in summary["drones"]:
            for m in METRICS:
                assert same_value(row[f"{drone['name']}.{m}"], drone[m]), (variant.name, drone["name"], m)
        assert same_value(row["swarm.min_separation_m"], summary["swarm"]["min_separation_m"])
    # The sweep changes what it says it changes: seeds, gains and wind all move the result.
    rms = [float(r["q.rms_error_m"]) for r in rows]
    assert len(set(rms)) == 12
    assert float(rows[0]["q.overshoot_pct"]) != float(rows[8]["q.overshoot_pct"])
    png = (out / "sweep.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5000
    # x: the three gains (categories); one line with its seed band per wind.
    gp = (out / "sweep.gp").read_text()
    assert gp.count("with linespoints") == 2 and gp.count("filledcurves") == 2
    assert '"[8, 8, 8]" 0, "[12, 12, 12]" 1, "[16, 16, 16]" 2' in gp


def wait_for_lines(path, n, proc, timeout=120):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if path.exists() and len(path.read_text().splitlines()) - 1 >= n:
            return
        assert proc.poll() is None, "the sweep ended before it could be stopped"
        time.sleep(0.01)
    raise AssertionError("the sweep made no progress")


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # A zombie (exited, not yet reaped by its new parent) is gone for our purpose.
    try:
        return Path(f"/proc/{pid}/stat").read_text().split(")")[-1].split()[0] != "Z"
    except FileNotFoundError:
        return False


def test_ctrl_c_lets_the_running_runs_finish_and_marks_none_ok_that_was_cut_short(tmp_path):
    whole = tmp_path / "whole"
    assert dronesim("sweep", SCENE, *GRID, "--out", str(whole)).returncode == 0
    out = tmp_path / "stopped"
    proc = subprocess.Popen([BIN, "sweep", SCENE, *GRID, "--out", str(out), "--jobs", "2"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, start_new_session=True)
    wait_for_lines(out / "joblog.txt", 2, proc)
    os.killpg(proc.pid, signal.SIGINT)  # what a Ctrl-C at the terminal sends to the sweep's group
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "interrupted" in err
    # The runs in flight finished (GNU parallel and its runs are not in the terminal's group):
    # every summary is a whole run's, and joblog.txt lists each of them.
    summaries = list((out / "runs").glob("*/summary.json"))
    assert 2 <= len(summaries) < 12
    for s in summaries:
        assert "interrupted" not in json.loads(s.read_text()), s
    assert len(joblog(out / "joblog.txt")) == len(summaries)
    rows = read_csv(out / "sweep.csv")
    assert sum(r["status"] == "ok" for r in rows) == len(summaries)
    assert not (out / "sweep.lock").exists()
    r = dronesim("sweep", SCENE, *GRID, "--out", str(out), "--resume")
    assert r.returncode == 0, r.stderr
    assert (out / "sweep.csv").read_text() == (whole / "sweep.csv").read_text()


def test_a_run_cut_short_is_not_ok(tmp_path):
    out = tmp_path / "s"
    assert dronesim("sweep", SCENE, "--set", "world.wind.velocity=[[0,0,0],[1,0,0]]", "--out", str(out)).returncode == 0
    first = sorted((out / "runs").glob("*/summary.json"))[0]
    cut = json.loads(first.read_text())
    cut["interrupted"] = True
    first.write_text(json.dumps(cut))
    r = dronesim("sweep", "--gather", str(out))
    assert r.returncode == 1
    rows = read_csv(out / "sweep.csv")
    assert [r["status"] for r in rows] == ["failed", "ok"]
    assert "interrupted" in rows[0]["error"]


def test_killed_sweep_resumes_only_what_is_missing(tmp_path):
    whole = tmp_path / "whole"
    assert dronesim("sweep", SCENE, *GRID, "--out", str(whole)).returncode == 0
    out = tmp_path / "killed"
    proc = subprocess.Popen([BIN, "sweep", SCENE, *GRID, "--out", str(out), "--jobs", "1"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    wait_for_lines(out / "joblog.txt", 4, proc)
    os.killpg(proc.pid, signal.SIGKILL)  # the sweep (GNU parallel runs in its own group): a crash
    proc.wait()
    # GNU parallel, told by the sweep's death (SIGHUP), finishes the run in flight and starts
    # no other; until it has, a --resume is refused (two copies of one run would share a folder).
    lock = [int(p) for p in (out / "sweep.lock").read_text().split()]
    assert len(lock) == 2 and lock[0] == proc.pid
    deadline = time.time() + 60
    while alive(lock[1]) and time.time() < deadline:
        time.sleep(0.05)
    assert not alive(lock[1]), "GNU parallel went on after the sweep was killed"
    before = {seq for seq, code in joblog(out / "joblog.txt") if code == 0}
    assert 4 <= len(before) < 12
    r = dronesim("sweep", SCENE, *GRID, "--out", str(out), "--resume")
    assert r.returncode == 0, r.stderr
    log = joblog(out / "joblog.txt")
    after = [seq for seq, _ in log[len(before):]]
    assert sorted(after) == sorted(set(range(1, 13)) - before)  # only the missing ones ran
    assert (out / "sweep.csv").read_text() == (whole / "sweep.csv").read_text()
    # Beside a sweep still running there (a live pid in the lock: this test's), refused.
    (out / "sweep.lock").write_text(f"{os.getpid()}\n")
    r = dronesim("sweep", SCENE, *GRID, "--out", str(out), "--resume")
    assert r.returncode == 2 and f"a sweep is still running in {out} (pid {os.getpid()})" in r.stderr, r.stderr
    (out / "sweep.lock").unlink()
    # A resumed sweep must be the same sweep.
    r = dronesim("sweep", SCENE, "--set", "drones[q].controller.gains.kp=[[9,9,9]]", "--out", str(out), "--resume")
    assert r.returncode == 2 and "--resume" in r.stderr and "differs" in r.stderr


def test_a_failing_variant_is_reported_and_the_others_complete(tmp_path):
    out = tmp_path / "sweep"
    # duration 1e8 s is a valid scene, but its run is refused by the run budget (1e10 drone-ticks).
    r = dronesim("sweep", SCENE, "--set", "duration=[2, 1e8, 1.5]", "--out", str(out))
    assert r.returncode == 1
    assert "1 failed" in r.stderr
    rows = read_csv(out / "sweep.csv")
    assert [row["status"] for row in rows] == ["ok", "failed", "ok"]
    assert "drone-ticks" in rows[1]["error"] and "--max-work" in rows[1]["error"]
    assert rows[1]["q.final_error_m"] == "" and rows[0]["q.final_error_m"] != ""
    assert [code != 0 for _, code in sorted(joblog(out / "joblog.txt"))] == [False, True, False]


def test_slurm_array_run_task_by_task_gives_the_same_table(tmp_path):
    ref = tmp_path / "parallel"
    assert dronesim("sweep", SCENE, *GRID, "--out", str(ref)).returncode == 0
    out = tmp_path / "slurm"
    r = dronesim("sweep", SCENE, *GRID, "--out", str(out), "--emit", "slurm", "--jobs", "4")
    assert r.returncode == 0, r.stderr
    script = out / "sweep.sbatch"
    assert "#SBATCH --array=0-11%4" in script.read_text()
    assert subprocess.run(["bash", "-n", str(script)]).returncode == 0
    assert not list((out / "runs").iterdir())  # it only wrote the script
    for task in range(12):
        env = dict(os.environ, SLURM_ARRAY_TASK_ID=str(task))
        t = subprocess.run(["bash", str(script)], env=env, capture_output=True, text=True)
        assert t.returncode == 0, t.stderr
    missing = subprocess.run(["bash", str(script)], env=dict(os.environ, SLURM_ARRAY_TASK_ID="12"),
                             capture_output=True, text=True)
    assert missing.returncode == 2 and "no variant 12" in missing.stderr
    r = dronesim("sweep", "--gather", str(out))
    assert r.returncode == 0, r.stdout + r.stderr
    assert (out / "sweep.csv").read_text() == (ref / "sweep.csv").read_text()


def test_gather_marks_missing_runs(tmp_path):
    out = tmp_path / "jobs"
    assert dronesim("sweep", SCENE, "--seeds", "3..5", "--out", str(out), "--emit", "jobs").returncode == 0
    first = (out / "jobs.txt").read_text().splitlines()[0]
    assert "DRONESIM_THREADS=${DRONESIM_THREADS:-1} " in first  # the jobs share the cores: one thread each
    assert subprocess.run(["bash", "-c", first]).returncode == 0
    r = dronesim("sweep", "--gather", str(out), "--metric", "q.rms_error_m")
    assert r.returncode == 1 and "1 ok, 0 failed, 2 missing" in r.stdout
    assert [row["status"] for row in read_csv(out / "sweep.csv")] == ["ok", "missing", "missing"]


@pytest.mark.parametrize("args, says", [
    (["--set", "world.wnd.velocity=[[0,0,0]]"], "did you mean 'wind'"),
    (["--set", "drones[q].controller.gains.kp=[[8,8,8],[-1,2,3]]"], "the value [-1, 2, 3] makes the scene invalid"),
    (["--set", "drones[nobody].controller.gains.kp=[[8,8,8]]"], "no entry of drones is named 'nobody'"),
    (["--set", "drones[7].position=[[0,0,1]]"], "drones has 2 entries, no [7]"),
    (["--set", "duration"], "expected KEY=VALUES"),
    (["--set", "duration=[2"], "the values are not YAML"),
    (["--set", "a..b=1"], "malformed step"),
    (["--set", "duration=[1,2]", "--set", "duration=[3]"], "the key is swept twice"),
    (["--seeds", "5..2"], "expected A..B"),
    (["--metric", "rms_eror_m"], "did you mean 'rms_error_m'"),
])
def test_bad_set_exits_2_names_the_argument_and_writes_nothing(tmp_path, args, says):
    out = tmp_path / "sweep"
    before = set(glob.glob("/tmp/dronesim-sweep-*"))
    r = dronesim("sweep", SCENE, "--set", "duration=[2]", *args, "--out", str(out))
    assert r.returncode == 2
    lines = r.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("command-line:1:"), r.stderr
    assert says in lines[0]
    assert args[0] in lines[0]
    assert list(tmp_path.iterdir()) == []
    assert set(glob.glob("/tmp/dronesim-sweep-*")) == before


def test_the_error_names_which_set_and_where(tmp_path):
    r = dronesim("sweep", SCENE, "--set", "duration=[2]", "--set", "world.gravity=[9.81, -3]", "--out",
                 str(tmp_path / "s"))
    assert r.returncode == 2
    assert r.stderr.startswith("command-line:1:6: --set world.gravity: the value -3 makes the scene invalid: world.gravity:")


def test_folder_and_metric_errors_point_at_their_flag(tmp_path):
    full = tmp_path / "full"
    full.mkdir()
    (full / "keep.txt").write_text("mine")
    r = dronesim("sweep", SCENE, "--set", "duration=[2]", "--out", str(full))
    assert r.returncode == 2
    assert r.stderr.startswith("command-line:1:5: --out: "), r.stderr
    assert [p.name for p in full.iterdir()] == ["keep.txt"]
    r = dronesim("sweep", "--gather", str(tmp_path / "none"))
    assert r.returncode == 2 and r.stderr.startswith("command-line:1:2: --gather: no sweep.json"), r.stderr


def test_without_gnu_parallel_it_says_so_and_writes_nothing(tmp_path):
    r = dronesim("sweep", SCENE, "--out", str(tmp_path / "s"), env=dict(os.environ, PATH=str(tmp_path)))
    assert r.returncode == 2 and len(r.stderr.splitlines()) == 1
    assert "GNU parallel is not installed" in r.stderr
    assert list(tmp_path.iterdir()) == []


def test_an_existing_sweep_is_not_overwritten(tmp_path):
    out = tmp_path / "s"
    assert dronesim("sweep", SCENE, "--out", str(out), "--emit", "jobs").returncode == 0
    r = dronesim("sweep", SCENE, "--out", str(out), "--emit", "jobs")
    assert r.returncode == 2 and "already holds files" in r.stderr


def test_hosts_go_to_gnu_parallel_as_its_sshloginfile(tmp_path):
    # ":" is GNU parallel's name for this machine, so the ssh path runs here without ssh.
    hosts = tmp_path / "hosts.txt"
    hosts.write_text("2/:\n")
    out = tmp_path / "sweep"
    r = dronesim("sweep", SCENE, "--seeds", "1..3", "--out", str(out), "--hosts", str(hosts))
    assert r.returncode == 0, r.stderr
    lines = (out / "joblog.txt").read_text().splitlines()[1:]
    assert len(lines) == 3 and all(line.split("\t")[1] == ":" for line in lines)
    assert [row["status"] for row in read_csv(out / "sweep.csv")] == ["ok"] * 3


def sweep_on_hosts(tmp_path, hosts_text):
    """A two-seed sweep into tmp_path/sweep over a hosts file of this text: (result, hosts, out)."""
    hosts = tmp_path / "hosts.txt"
    hosts.write_text(hosts_text)
    out = tmp_path / "sweep"
    return dronesim("sweep", SCENE, "--seeds", "1..2", "--out", str(out), "--hosts", str(hosts)), hosts, out


@pytest.mark.parametrize("text,says", [
    ("@@@ !!!\n", "hosts.txt:1:1: hosts: not an ssh login ([N/][user@]host, or ':' for this machine): '@@@ !!!'"),
    ("# only a comment\n\n", "hosts.txt:1:1: hosts: no ssh login in the file"),
    ("good.example\n  bad host; rm -rf /\n", "hosts.txt:2:3: hosts: not an ssh login"),
])
def test_a_bad_hosts_file_is_one_line_before_anything_is_written(tmp_path, text, says):
    r, hosts, out = sweep_on_hosts(tmp_path, text)
    assert r.returncode == 2, r.stderr
    assert r.stderr.count("\n") == 1 and says in r.stderr, r.stderr
    assert not out.exists() and list(tmp_path.iterdir()) == [hosts]


def test_a_missing_hosts_file_is_one_line(tmp_path):
    out = tmp_path / "sweep"
    r = dronesim("sweep", SCENE, "--out", str(out), "--hosts", str(tmp_path / "nope.txt"))
    assert r.returncode == 2 and "nope.txt:1:1: hosts: cannot read" in r.stderr, r.stderr
    assert not out.exists()


def test_a_host_that_cannot_be_reached_leaves_nothing_behind(tmp_path):
    # A port nobody listens on: ssh is refused at once (or is missing: GNU parallel fails too).
    r, _, out = sweep_on_hosts(tmp_path, "ssh -p 1 -o BatchMode=yes 127.0.0.1\n")
    assert r.returncode == 1, r.stderr
    assert "dronesim: error: sweep: no run finished" in r.stderr and "removed" in r.stderr, r.stderr
    assert not out.exists()


def test_it_says_how_many_runs_at_once_and_how_long_before_running(tmp_path):
    r = dronesim("sweep", SCENE, "--seeds", "1..3", "--jobs", "2", "--out", str(tmp_path / "a"))
    assert r.returncode == 0, r.stderr
    assert "sweep: running 3 variants, 2 at a time: about " in r.stdout, r.stdout
    r = dronesim("sweep", SCENE, "--seeds", "1..2", "--jobs", "0", "--out", str(tmp_path / "b"))
    assert r.returncode == 0, r.stderr
    assert "(one per core) at a time" in r.stdout, r.stdout
