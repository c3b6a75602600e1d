#!/usr/bin/env bash
# End-to-end tests of `dustdem campaign` (the MPI tier, style.md §12). A plain driver, not an
# MPI program: it starts `mpiexec -n K --oversubscribe dustdem campaign ...` itself, since
# mpiexec may not be run from inside an MPI-initialised process.
#
# usage: campaign_cli_test.sh SCENARIO DUSTDEM MPIEXEC SOURCE_DIR WORK_DIR
#   SCENARIO: smoke_np2 | np1 | more_workers | failing_task | kill_resume | signal_stop |
#             heartbeat | serial_stop | bad_input | from_files | mass_ratio
# smoke_np2 leaves WORK_DIR/smoke_np2/smoke.h5, the uninterrupted 2-rank run of
# jobs/smoke.json that np1, more_workers, kill_resume, signal_stop, heartbeat and serial_stop
# compare with.
set -uo pipefail

scenario=$1
dustdem=$2
mpiexec=$3
source_dir=$4
work=$5/$scenario

export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
python=/usr/bin/python3
checker="$source_dir/tests/mpi/check_campaign_file.py"
source "$source_dir/tests/support/session_pids.sh"  # session_pids SID
smoke="$source_dir/jobs/smoke.json"
reference="$5/smoke_np2/smoke.h5"

fail() {
    echo "FAIL [$scenario]: $*" >&2
    exit 1
}
note() { echo "[$scenario] $*" >&2; }

# run_campaign K LOG ARGS...: runs `dustdem campaign ARGS` on K ranks; sets rc. K = 0 runs
# the binary directly (an MPI singleton): Open MPI's mpiexec takes 1-2 s to wind down a job
# that exits non-zero, which would dominate the bad-input cases.
run_campaign() {
    local ranks=$1 log=$2
    shift 2
    if [ "$ranks" -eq 0 ]; then
        "$dustdem" campaign "$@" >"$log.out" 2>"$log.err"
    else
        "$mpiexec" -n "$ranks" --oversubscribe "$dustdem" campaign "$@" >"$log.out" 2>"$log.err"
    fi
    rc=$?
}

# status_json FILE KEY: one number from `campaign status --json` (counts.KEY or a top key).
status_field() {
    "$dustdem" campaign status "$1" --json |
        "$python" -c "import json,sys; d=json.load(sys.stdin); k=sys.argv[1]; print(d['counts'][k] if k in d['counts'] else d[k])" "$2"
}

rm -rf "$work"
mkdir -p "$work"
cd "$work" || fail "cannot enter $work"

case "$scenario" in

smoke_np2)
    run_campaign 2 run run "$smoke" --out smoke.h5
    [ "$rc" -eq 0 ] || fail "campaign run exited $rc: $(cat run.err)"
    grep -q '^\[8/8\] task' run.err || fail "no progress line [8/8] on stderr: $(cat run.err)"
    grep -q 'campaign-layer overhead' run.err || fail "no summary: $(cat run.err)"
    "$python" "$checker" layout smoke.h5 --all-done || fail "the file does not match design.md §5"
    [ "$(status_field smoke.h5 done)" = 8 ] || fail "status --json does not count 8 done"
    [ "$(status_field smoke.h5 tasks)" = 8 ] || fail "status --json does not count 8 tasks"
    [ "$(status_field smoke.h5 eta_s)" = 0.0 ] || fail "eta_s of a finished campaign is not 0"
    "$dustdem" campaign status smoke.h5 >status.txt || fail "campaign status exited $?"
    grep -q 'frictionless_tvis6 .*4/4' status.txt || fail "no per-model line: $(cat status.txt)"
    # The same command again continues the (finished) campaign instead of starting over.
    cp smoke.h5 again.h5
    run_campaign 2 again run "$smoke" --out again.h5
    [ "$rc" -eq 0 ] || fail "a second campaign run exited $rc: $(cat again.err)"
    grep -q '8 done, 0 to run' again.err || fail "the second run did not resume: $(cat again.err)"
    "$python" "$checker" compare smoke.h5 again.h5 || fail "the second run changed results"
    [ ! -e smoke.h5.lock ] || fail "the run left its lock file behind"
    # snapshots.tasks = [7]: that task's frames, with the XDMF index beside them.
    [ -e smoke_snapshots/task_000007.xdmf ] || fail "no snapshot XDMF for task 7"
    "$python" - <<'EOF' || fail "the snapshot file of task 7 is not as expected"
import h5py
with h5py.File("smoke_snapshots/task_000007.h5", "r") as f:
    assert f.attrs["format"] in (b"dustdem-snapshots", "dustdem-snapshots")
    frames = list(f["frames"])
    assert len(frames) >= 3, frames
    assert f["frames"][frames[-1]]["position_m"].shape == (40, 3)
EOF
    [ "$(ls smoke_snapshots | wc -l)" = 2 ] || fail "snapshots of other tasks: $(ls smoke_snapshots)"
    ;;

np1)
    run_campaign 1 run run "$smoke" --out smoke.h5
    [ "$rc" -eq 0 ] || fail "campaign run on 1 rank exited $rc: $(cat run.err)"
    grep -q 'on 1 rank' run.err || fail "the single rank did not run the tasks itself: $(cat run.err)"
    "$python" "$checker" layout smoke.h5 --all-done || fail "the file does not match design.md §5"
    "$python" "$checker" compare smoke.h5 "$reference" || fail "1 rank and 2 ranks differ"
    ;;

more_workers)
    # 2 workers for 1 task and 3 workers for 2 tasks: idle workers must be stopped cleanly.
    # Both grids are subsets of smoke.json's, so the results must equal the smoke run's.
    "$python" - "$smoke" <<'EOF'
import json, sys
c = json.load(open(sys.argv[1]))
c.pop("snapshots")
one = dict(c, name="one_task", models=[c["models"][0]], v_col_m_s=[50.0], b_off2=[0.5])
two = dict(c, name="two_tasks", models=[c["models"][1]], v_col_m_s=[10.0], b_off2=[0.0, 0.5])
json.dump(one, open("one_task.json", "w"))
json.dump(two, open("two_tasks.json", "w"))
EOF
    run_campaign 3 one run one_task.json --out one.h5
    [ "$rc" -eq 0 ] || fail "3 ranks, 1 task: exited $rc: $(cat one.err)"
    run_campaign 4 two run two_tasks.json --out two.h5
    [ "$rc" -eq 0 ] || fail "4 ranks, 2 tasks: exited $rc: $(cat two.err)"
    for f in one.h5 two.h5; do
        "$python" "$checker" layout "$f" --all-done || fail "$f does not match design.md §5"
        "$python" "$checker" compare "$f" "$reference" || fail "$f differs from the smoke run"
    done
    ;;

failing_task)
    # One task fails deterministically: at 10 m/s the run needs more than max_steps = 6000
    # steps (C b_max/v_col alone is ~0.3 us = 15,000 steps), at 100 m/s it needs < 4000.
    "$python" - "$smoke" <<'EOF'
import json, sys
c = json.load(open(sys.argv[1]))
c.pop("snapshots")
c.update(name="failing", models=[c["models"][0]], v_col_m_s=[10.0, 100.0], b_off2=[0.0],
         end={"floor_us": 0.02}, max_steps=6000, max_attempts=2)
json.dump(c, open("failing.json", "w"))
EOF
    run_campaign 2 run run failing.json --out failing.h5
    [ "$rc" -eq 1 ] || fail "a campaign with a failed task exited $rc, not 1: $(cat run.err)"
    grep -q 'FAILED (attempt 2 of 2, giving up)' run.err || fail "no failure line: $(cat run.err)"
    "$dustdem" campaign status failing.h5 --json >status.json || fail "status exited $?"
    "$python" - <<'EOF' || fail "status --json does not show the failure: $(cat status.json)"
import json
s = json.load(open("status.json"))
assert s["counts"] == {"pending": 0, "running": 0, "done": 1, "failed": 1}, s["counts"]
assert len(s["failed"]) == 1, s["failed"]
f = s["failed"][0]
assert f["task"] == 0 and f["attempts"] == 2, f
assert "step cap" in f["error"] and "6000" in f["error"], f["error"]
EOF
    "$python" "$checker" layout failing.h5 || fail "failing.h5 does not match design.md §5"
    # A resume does not rerun a task that used up its attempts, and still exits 1.
    run_campaign 2 resume resume failing.h5
    [ "$rc" -eq 1 ] || fail "resume of a spent failure exited $rc, not 1"
    grep -q '1 done, 0 to run' resume.err || fail "resume reran a spent task: $(cat resume.err)"
    ;;

kill_resume)
    # Start a 2-rank campaign, kill -9 it once at least one task is done but not all, resume,
    # and compare every result with the uninterrupted run: bitwise equal, wall times aside.
    # mpiexec runs in a session of its own (setsid), and the kill goes to every process of
    # that session: Open MPI puts each rank in a process group of its own, and a rank that
    # outlived mpiexec would finish its task behind the test's back.
    setsid "$mpiexec" -n 2 --oversubscribe "$dustdem" campaign run "$smoke" --out smoke.h5 \
        >run.out 2>run.err &
    pid=$!
    kill_session() {
        local left
        for _ in $(seq 1 200); do
            left=$(session_pids "$pid")
            [ -z "$left" ] && return 0
            kill -KILL $left 2>/dev/null
            sleep 0.05
        done
        fail "processes of the killed campaign survive: $left"
    }
    done_count=0
    for _ in $(seq 1 600); do
        if [ -e smoke.h5 ]; then
            start=$(date +%s%N)
            done_count=$(status_field smoke.h5 done 2>/dev/null || echo 0)
            took_ms=$((($(date +%s%N) - start) / 1000000))
            if [ "$took_ms" -gt 5000 ]; then
                kill_session
                fail "status on a running campaign took $took_ms ms"
            fi
            [ "$done_count" -ge 1 ] && break
        fi
        sleep 0.05
    done
    kill_session
    wait "$pid" 2>/dev/null
    note "killed the run with $done_count task(s) done"
    [ "$done_count" -ge 1 ] || fail "no task was done before the time-out"
    left=$(status_field smoke.h5 done)
    [ "$left" -lt 8 ] || fail "all tasks were done before the kill; the test proves nothing"
    "$dustdem" campaign status smoke.h5 >status.txt || fail "status after the kill exited $?"
    run_campaign 2 resume resume smoke.h5
    [ "$rc" -eq 0 ] || fail "campaign resume exited $rc: $(cat resume.err)"
    grep -q "$left done, $((8 - left)) to run" resume.err ||
        fail "resume did not pick up where the run stopped: $(cat resume.err)"
    "$python" "$checker" layout smoke.h5 --all-done || fail "the resumed file does not match §5"
    "$python" "$checker" compare smoke.h5 "$reference" || fail "resumed results differ"
    ;;

signal_stop)
    # SIGUSR1 to mpiexec (forwarded to every rank): no new tasks, the task in flight ends,
    # the file is closed, exit 3 (stopped, resumable) with the resume command; resuming
    # completes the campaign.
    "$mpiexec" -n 2 --oversubscribe "$dustdem" campaign run "$smoke" --out smoke.h5 \
        >run.out 2>run.err &
    pid=$!
    for _ in $(seq 1 600); do
        [ -e smoke.h5 ] && [ "$(status_field smoke.h5 done 2>/dev/null || echo 0)" -ge 1 ] && break
        sleep 0.05
    done
    kill -USR1 "$pid"
    wait "$pid"
    rc=$?
    [ "$rc" -eq 3 ] || fail "a campaign stopped by a signal exited $rc, not 3: $(cat run.err)"
    grep -q 'continue with: mpirun -np 2 dustdem campaign resume smoke.h5' run.err ||
        fail "no resume command in the message: $(cat run.err)"
    [ "$(status_field smoke.h5 running)" = 0 ] || fail "a task was left running after a graceful stop"
    # With --grace-s 0 the task in flight is given up at once: the job is aborted (MPI_Abort,
    # exit 1, not 3), the file stays valid, and the next resume reruns what is not done.
    before=$(status_field smoke.h5 done)
    "$mpiexec" -n 2 --oversubscribe "$dustdem" campaign resume smoke.h5 --grace-s 0 \
        >abort.out 2>abort.err &
    pid=$!
    for _ in $(seq 1 600); do
        [ "$(status_field smoke.h5 done 2>/dev/null || echo 0)" -gt "$before" ] && break
        sleep 0.05
    done
    kill -USR1 "$pid"
    wait "$pid"
    rc=$?
    if grep -q 'grace period of 0s ran out' abort.err; then
        [ "$rc" -ne 0 ] && [ "$rc" -ne 3 ] || fail "an aborted campaign exited $rc"
        grep -q 'continue with: mpirun -np 2 dustdem campaign resume smoke.h5' abort.err ||
            fail "no resume command in the abort message: $(cat abort.err)"
    else  # the task in flight ended in the 2 ms before rank 0 looked: a graceful stop
        [ "$rc" -eq 3 ] || fail "a stopped campaign exited $rc, not 3: $(cat abort.err)"
        note "no task was in flight when the signal came; the abort path was not exercised"
    fi
    "$python" "$checker" layout smoke.h5 || fail "the aborted campaign left an invalid file"
    run_campaign 2 resume resume smoke.h5
    [ "$rc" -eq 0 ] || fail "campaign resume exited $rc: $(cat resume.err)"
    "$python" "$checker" compare smoke.h5 "$reference" || fail "resumed results differ"
    ;;

heartbeat)
    # --progress-s 0.02: the rank running a task prints a line at least every 0.02 s while it
    # runs (task, model, v_col, B_off^2, simulated time against the planned end, steps/s,
    # contacts, N_lar), on 1 rank and on 2 ranks; the results stay bitwise those of the
    # reference run, which printed no such line. The 4 tasks at 10 m/s take 0.2-0.5 s each
    # (0.2 s on CI's machine), so a period well below that beats in every task on any machine;
    # at 0.2 s a fast machine finished every task before its first line was due.
    "$python" - "$smoke" <<'EOF'
import json, sys
c = json.load(open(sys.argv[1]))
c.pop("snapshots")
json.dump(dict(c, name="slow", v_col_m_s=[10.0]), open("slow.json", "w"))
EOF
    line='^campaign: task [0-9]+ (frictional_tvis0|frictionless_tvis6) v=10 m/s B²=0\.(000|500)'
    line+=' \(rank RANK\): t = [0-9.]+ / [0-9.]+ µs( before contact)?, step [0-9]+,'
    line+=' [0-9.e+-]+ steps/s, [0-9]+ contacts, N_lar [0-9]+$'
    for ranks in 1 2; do
        run_campaign "$ranks" "np$ranks" run slow.json --out "np$ranks.h5" --progress-s 0.02
        [ "$rc" -eq 0 ] || fail "$ranks rank(s): exited $rc: $(cat "np$ranks.err")"
        pattern=${line/RANK/$((ranks - 1))}  # the rank that runs the tasks
        beats=$(grep -cE "$pattern" "np$ranks.err")
        [ "$beats" -ge 1 ] || fail "$ranks rank(s): no heartbeat line: $(cat "np$ranks.err")"
        note "$ranks rank(s): $beats heartbeat line(s), e.g. $(grep -m1 -E "$pattern" "np$ranks.err")"
        "$python" "$checker" layout "np$ranks.h5" --all-done || fail "np$ranks.h5 does not match §5"
        "$python" "$checker" compare "np$ranks.h5" "$reference" ||
            fail "$ranks rank(s): the results with heartbeats differ from the reference run"
    done
    # The flag is checked before anything is run or created.
    for bad in 0 -1 nan inf x; do
        run_campaign 0 bad run slow.json --out bad.h5 --progress-s "$bad"
        [ "$rc" -eq 2 ] || fail "--progress-s $bad: exited $rc, not 2"
        grep -qF -- "--progress-s" bad.err || fail "--progress-s $bad: not named: $(cat bad.err)"
        [ ! -e bad.h5 ] || fail "--progress-s $bad: the file was created"
    done
    run_campaign 0 bad resume np1.h5 --progress-s 0
    [ "$rc" -eq 2 ] && grep -qF -- "--progress-s" bad.err || fail "resume --progress-s 0: rc $rc"
    ;;

serial_stop)
    # One rank, --grace-s 0: SIGUSR1 while a task runs is acknowledged at once, once, by the
    # running task, which is given up at the next step (it stays pending, its attempt not
    # counted); the campaign exits 3 with the resume command, and the resume completes it,
    # bitwise equal to the reference. (Before issue #11 the task ran to its end first.)
    "$python" - "$smoke" <<'EOF'
import json, sys
c = json.load(open(sys.argv[1]))
c.pop("snapshots")
json.dump(dict(c, name="slow", v_col_m_s=[10.0]), open("slow.json", "w"))
EOF
    "$mpiexec" -n 1 --oversubscribe "$dustdem" campaign run slow.json --out slow.h5 \
        --progress-s 0.02 --grace-s 0 >run.out 2>run.err &
    pid=$!
    for _ in $(seq 1 600); do  # until the first task is running (its first heartbeat)
        grep -q '^campaign: task .* (rank 0): t = ' run.err && break
        sleep 0.02
    done
    kill -USR1 "$pid"
    wait "$pid"
    rc=$?
    [ "$rc" -eq 3 ] || fail "a stopped single-rank campaign exited $rc, not 3: $(cat run.err)"
    grep -q 'continue with: dustdem campaign resume slow.h5' run.err ||
        fail "no resume command in the message: $(cat run.err)"
    if grep -q 'stopping between tasks' run.err; then
        note "the signal came between two tasks; the in-task stop was not exercised"
    else
        [ "$(grep -c 'stop requested (signal 10) during task' run.err)" -eq 1 ] ||
            fail "the running task did not acknowledge the stop exactly once: $(cat run.err)"
        grep -q 'giving it up now (--grace-s 0)' run.err || fail "no grace in the ack: $(cat run.err)"
        grep -qE '→ given up after [0-9.]+ s \(attempt not counted, task pending\)' run.err ||
            fail "the running task was not given up: $(cat run.err)"
        [ "$(grep -c '→ f_gro=' run.err)" -eq "$(status_field slow.h5 done)" ] ||
            fail "a task ended after the stop: $(cat run.err)"
    fi
    done_count=$(status_field slow.h5 done)
    [ "$done_count" -lt 4 ] || fail "$done_count of 4 tasks done after the stop: $(cat run.err)"
    [ "$(status_field slow.h5 running)" = 0 ] || fail "a task was left running"
    [ "$(status_field slow.h5 pending)" = $((4 - done_count)) ] || fail "tasks not pending"
    run_campaign 1 resume resume slow.h5
    [ "$rc" -eq 0 ] || fail "campaign resume exited $rc: $(cat resume.err)"
    grep -q "$done_count done, $((4 - done_count)) to run" resume.err ||
        fail "resume did not pick up where the run stopped: $(cat resume.err)"
    "$python" "$checker" compare slow.h5 "$reference" || fail "resumed results differ"
    ;;

dry_run)
    # `campaign run --dry-run` changes nothing, times each model on its own first task in
    # schedule order (lowest v_col, highest B_off^2: tasks 1 and 5 of jobs/smoke.json), and
    # costs every task at its own model's time per step; on a finished campaign nothing is
    # left to run and the file stays byte for byte as it was.
    run_campaign 0 dry run "$smoke" --out dry.h5 --dry-run --calibration-steps 50
    [ "$rc" -eq 0 ] || fail "the dry run exited $rc: $(cat dry.err)"
    [ ! -e dry.h5 ] && [ ! -e dry.h5.lock ] || fail "the dry run wrote $(ls)"
    grep -q 'frictionless_tvis6: task 5 ' dry.err || fail "no calibration line per model: $(cat dry.err)"
    "$python" - <<'EOF' || fail "the dry-run report is not what it must be: $(cat dry.out)"
import json
d = json.load(open("dry.out"))
cal = d["calibration"]
assert [c["model"] for c in cal] == ["frictional_tvis0", "frictionless_tvis6"], cal
assert [c["task"] for c in cal] == [1, 5], cal
assert all(c["steps"] == 50 and c["s_per_step"] > 0 for c in cal), cal
assert [(c["v_col_m_s"], c["b_off2"]) for c in cal] == [(10.0, 0.5)] * 2, cal
assert d["to_run"] == 8 and d["done"] == 0, d
# Both models have the same steps per task (one material, one end rule), so the cost is half
# the steps at each model's time per step.
threads = cal[0]["threads"]
expected = d["estimated_steps_left"] / 2 * sum(c["s_per_step"] for c in cal) * threads / 3600
assert abs(d["core_hours_left"] - expected) <= 1e-12 * expected, (d["core_hours_left"], expected)
assert d["core_hours_left_max"] > d["core_hours_left"], d
EOF
    cp "$reference" done.h5
    sum_before=$(sha256sum done.h5)
    run_campaign 0 dry_done run "$smoke" --out done.h5 --dry-run --calibration-steps 20
    [ "$rc" -eq 0 ] || fail "the dry run of a finished campaign exited $rc: $(cat dry_done.err)"
    grep -q '8 done, 0 failed, 0 still to run' dry_done.err ||
        fail "the dry run does not count the finished tasks: $(cat dry_done.err)"
    [ "$(sha256sum done.h5)" = "$sum_before" ] || fail "the dry run changed the campaign file"
    "$python" -c "import json; d = json.load(open('dry_done.out')); assert d['core_hours_left'] == 0, d" ||
        fail "a finished campaign has core-hours left: $(cat dry_done.out)"
    ;;

from_files)
    # design.md §3 `aggregates`: jobs/smoke.json with both sides read from the files
    # `dustdem aggregate` writes for realization 0 of its seed must give bitwise its results
    # (one text format per side), and a file changed afterwards must stop a resume.
    "$dustdem" aggregate --n 20 --seed 1 --out t.xyz >/dev/null || fail "aggregate (target) failed"
    "$dustdem" aggregate --n 20 --seed 1 --side projectile --out p.data >/dev/null ||
        fail "aggregate (projectile) failed"
    "$python" - "$smoke" <<'EOF' || fail "cannot write the config"
import json, sys
c = json.load(open(sys.argv[1]))
del c["n_tot"]
c["snapshots"] = {"tasks": []}
c["aggregates"] = {"target": {"file": "t.xyz"}, "projectile": {"file": "p.data"}}
json.dump(c, open("files.json", "w"))
EOF
    run_campaign 2 run run files.json --out files.h5
    [ "$rc" -eq 0 ] || fail "campaign run from files exited $rc: $(cat run.err)"
    "$python" "$checker" compare files.h5 "$reference" || fail "from files differs from seeds"
    "$python" - <<'EOF' || fail "/config does not pin the files"
import h5py, json
with h5py.File("files.h5", "r") as f:
    config = json.loads(f["config"][()])
target = config["aggregates"]["target"]
assert target["file"].endswith("/t.xyz") and target["file"].startswith("/"), target
assert len(target["sha256"]) == 64, target
EOF
    "$dustdem" aggregate --n 20 --seed 2 --out t.xyz >/dev/null || fail "aggregate (other) failed"
    "$python" - <<'EOF' || fail "cannot mark a task pending"
import h5py
with h5py.File("files.h5", "r+") as f:
    f["tasks/status"][0] = 0
EOF
    run_campaign 0 changed resume files.h5
    [ "$rc" -eq 2 ] || fail "a resume with a changed aggregate file exited $rc, not 2"
    grep -q "changed since the campaign was created" changed.err ||
        fail "the refusal does not say the file changed: $(cat changed.err)"
    ;;

mass_ratio)
    # design.md §3: a model with its own `aggregates` collides those; the others keep the
    # campaign's. jobs/smoke.json plus a third model, frictional_tvis0 at 30 + 10 monomers:
    # the smoke models' results must stay bitwise the reference's, the third's must be
    # bitwise `dustdem collide --n-tar 30 --n-pro 10` of the same seed, and reduce must list
    # the two frictional models as one mass-ratio family.
    "$python" - "$smoke" <<'EOF' || fail "cannot write the config"
import json, sys
c = json.load(open(sys.argv[1]))
c["snapshots"] = {"tasks": []}
third = dict(c["models"][0], name="frictional_tvis0_q0.33",
             aggregates={"target": {"kind": "bpca", "n": 30},
                         "projectile": {"kind": "bpca", "n": 10}})
c["models"].append(third)
c["b_off2"] = [0.0, 1.0]
json.dump(c, open("ratio.json", "w"))
json.dump({"end": c["end"], "model": "frictional_tvis0", "seed": c["seed"], "threads": 1},
          open("collide.json", "w"))
EOF
    run_campaign 2 run run ratio.json --out ratio.h5
    [ "$rc" -eq 0 ] || fail "campaign run with a model's own aggregates exited $rc: $(cat run.err)"
    for v in 10 50; do
        for b in 0 1; do
            "$dustdem" collide --config collide.json --n-tar 30 --n-pro 10 --v-col $v \
                --b-off2 $b --out "collide_${v}_${b}.json" >/dev/null 2>collide.err ||
                fail "collide --n-tar 30 --n-pro 10 failed: $(cat collide.err)"
        done
    done
    "$python" - "$reference" <<'EOF' || fail "the models' results are not what they must be"
import h5py, json, sys
with h5py.File("ratio.h5", "r") as f, h5py.File(sys.argv[1], "r") as ref:
    n_v, n_b = 2, 2
    for name in ("f_gro", "n_lar", "steps", "e_dis_tot_J"):
        mine, theirs = f["results/" + name][()], ref["results/" + name][()]
        # models 0 and 1 are the smoke's, on its B_off^2 = 0 column (the reference has 0, 0.5)
        for m in (0, 1):
            for v in range(n_v):
                task, ref_task = (m * n_v + v) * n_b, (m * n_v + v) * n_b
                assert mine[task] == theirs[ref_task], (name, m, v, mine[task], theirs[ref_task])
    for v_index, v in enumerate((10, 50)):
        for b_index, b in enumerate((0, 1)):
            task = (2 * n_v + v_index) * n_b + b_index
            expected = json.load(open(f"collide_{v}_{b}.json"))
            assert expected["n_tar"] == 30 and expected["n_pro"] == 10, expected
            for name in ("f_gro", "n_lar", "steps", "e_dis_tot_J"):
                assert f["results/" + name][task] == expected[name], (name, v, b)
            assert f["results/f_gro"][task] == (f["results/n_lar"][task] - 30) / 10
EOF
    "$dustdem" reduce ratio.h5 >reduce.out 2>reduce.err || fail "reduce failed: $(cat reduce.err)"
    grep -q "frictional_tvis0_q0.33: N_tar 30, N_pro 10, N_pro/N_tar 0.333" reduce.out ||
        fail "reduce does not list the mass-ratio family: $(cat reduce.out)"
    ;;

bad_input)
    # Each malformed config exits 2 with a message naming the key, and leaves no file.
    "$python" - "$smoke" <<'EOF'
import json, sys
base = json.load(open(sys.argv[1]))
def variant(name, change):
    c = json.loads(json.dumps(base))
    change(c)
    json.dump(c, open(f"bad_{name}.json", "w"))
variant("unknown_key", lambda c: c.update(n_totl=40))
variant("wrong_type", lambda c: c.update(n_tot="40"))
variant("v_zero", lambda c: c.update(v_col_m_s=[0.0, 10.0]))
variant("b_outside", lambda c: c.update(b_off2=[0.0, 1.5]))
variant("n_odd", lambda c: c.update(n_tot=41))
variant("n_small", lambda c: c.update(n_tot=0))
variant("duplicate_model", lambda c: c["models"][1].update(name=c["models"][0]["name"]))
variant("empty_models", lambda c: c.update(models=[]))
variant("empty_b", lambda c: c.update(b_off2=[]))
variant("unknown_preset", lambda c: c["material"].update(preset="basalt"))
variant("negative_tvis", lambda c: c["models"][0].update(t_vis_ps=-6))
variant("bad_override", lambda c: c["models"][0].update(material={"youngs_modulus_Pa": -7e9}))
variant("unknown_model_key", lambda c: c["models"][0].update(frction=True))
variant("missing_seed", lambda c: c.pop("seed"))
variant("unsorted_v", lambda c: c.update(v_col_m_s=[50.0, 10.0]))
variant("bad_end", lambda c: c["end"].update(max_extensions=-1))
EOF
    printf '{"name": "broken", "n_tot": 40,,}' >bad_syntax.json
    check_bad() {  # check_bad KEY-IN-MESSAGE RANKS ARGS...
        local key=$1 ranks=$2
        shift 2
        run_campaign "$ranks" case "$@"
        [ "$rc" -eq 2 ] || fail "'campaign $*' exited $rc, not 2: $(cat case.err)"
        grep -qF -- "$key" case.err || fail "'campaign $*': the message does not name '$key': $(cat case.err)"
        local left
        left=$(ls -A | grep -v -E '^(bad_.*\.json|case\.(out|err)|other\.h5|other\.sha|plain\.txt)$')
        [ -z "$left" ] || fail "'campaign $*' left files behind: $left"
    }
    check_bad "/n_totl" 0 run bad_unknown_key.json --out out.h5
    check_bad "/n_tot" 2 run bad_wrong_type.json --out out.h5
    check_bad "/v_col_m_s/0" 0 run bad_v_zero.json --out out.h5
    check_bad "/b_off2/1" 0 run bad_b_outside.json --out out.h5
    check_bad "/n_tot = 41" 0 run bad_n_odd.json --out out.h5
    check_bad "/n_tot = 0" 0 run bad_n_small.json --out out.h5
    check_bad "/models/1/name" 0 run bad_duplicate_model.json --out out.h5
    check_bad "/models = []" 0 run bad_empty_models.json --out out.h5
    check_bad "/b_off2 = []" 0 run bad_empty_b.json --out out.h5
    check_bad "/material/preset" 0 run bad_unknown_preset.json --out out.h5
    check_bad "/models/0/t_vis_ps" 0 run bad_negative_tvis.json --out out.h5
    check_bad "/models/0/material/youngs_modulus_Pa" 0 run bad_bad_override.json --out out.h5
    check_bad "/models/0/frction" 0 run bad_unknown_model_key.json --out out.h5
    check_bad "/seed" 0 run bad_missing_seed.json --out out.h5
    check_bad "/v_col_m_s/1" 0 run bad_unsorted_v.json --out out.h5
    check_bad "/end/max_extensions" 0 run bad_bad_end.json --out out.h5
    check_bad "not valid JSON" 2 run bad_syntax.json --out out.h5
    check_bad "missing_dir" 0 run "$smoke" --out missing_dir/out.h5
    check_bad "nonexistent.json" 0 run nonexistent.json --out out.h5
    check_bad "--out" 0 run "$smoke"
    check_bad "--frobnicate" 0 run "$smoke" --out out.h5 --frobnicate
    check_bad "does not exist" 0 resume nothing.h5
    echo "not a campaign file" >plain.txt
    check_bad "plain.txt" 0 resume plain.txt
    # An existing file made from another config is refused and left untouched.
    cp "$reference" other.h5
    sha256sum other.h5 >other.sha
    "$python" - "$smoke" <<'EOF'
import json, sys
c = json.load(open(sys.argv[1]))
c["seed"] = 2
json.dump(c, open("bad_other_config.json", "w"))
EOF
    check_bad "another config" 2 run bad_other_config.json --out other.h5
    sha256sum -c --quiet other.sha || fail "the existing file was modified"
    "$dustdem" campaign status missing.h5 >case.out 2>case.err
    [ $? -eq 2 ] || fail "status of a missing file did not exit 2"
    ;;

*)
    fail "unknown scenario"
    ;;
esac
note "passed"
