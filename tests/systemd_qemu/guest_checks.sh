#!/bin/bash
# Runs inside the guest, as a oneshot unit after multi-user.target, with systemd 252 as PID 1 and
# the project installed by `cmake --install`. Each check prints "CHECK <name>: PASS|FAIL <why>";
# the verdict goes to qemu through isa-debug-exit (0 -> qemu exits 1 = pass). Outputs (journal,
# systemctl status) go to the 9p share for the host to keep.
set -u
prefix=@PREFIX@
share=/share
failures=0
mkdir -p "$share" && mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144 host0 "$share" ||
  echo "HIL-SYSTEMD-QEMU: cannot mount the share"
out="$share/out"
mkdir -p "$out"

say() { echo "HIL-SYSTEMD-QEMU: $*" | tee -a "$out/results.txt" > /dev/console; }
pass() { say "CHECK $1: PASS $2"; }
fail() { say "CHECK $1: FAIL $2"; failures=$((failures + 1)); }
prop() { systemctl show -P "$2" "$1"; }  # unit property
main_pid() { prop "$1" MainPID; }
journal() { journalctl --namespace=hil --no-pager -o cat -u "$1" "${@:2}"; }

# Runs the command $2.. every half second until it succeeds or $1 seconds have passed (a deadline,
# not a count: systemctl itself takes a good part of a second on an emulated CPU).
wait_for() {
  local end=$((SECONDS + $1))
  shift
  while ((SECONDS < end)); do
    "$@" && return 0
    sleep 0.5
  done
  "$@"
}
prop_matches() { [[ "$(prop "$1" "$2")" =~ $3 ]]; }
journal_has() { journal "$1" | grep -qF -- "$2"; }
# Waits up to $3 s until property $2 of unit $1 matches the regular expression $4.
wait_prop() { wait_for "$3" prop_matches "$1" "$2" "$4"; }
# Waits up to $2 s until the unit's journal contains the fixed string $3.
wait_journal() { wait_for "$2" journal_has "$1" "$3"; }

# The decimal number of a hexadecimal Cap* line of /proc/PID/status.
cap_of() { printf '%d' "0x$(sed -n "s/^$2:\t*//p" "/proc/$1/status")"; }

save_status() { systemctl status --no-pager "$1" > "$out/status-$1.txt" 2>&1 || true; }

say "boot: $(uname -r), systemd $(systemctl --version | head -1 | cut -d' ' -f2), $(nproc) CPUs, up $(cut -d' ' -f1 /proc/uptime) s"

# --- 1. READY with the STATUS text, the journal namespace -------------------------------------
t0=$(date +%s%N)
if systemctl start hil-rig@a.service; then
  t1=$(date +%s%N)
  status=$(prop hil-rig@a StatusText)
  if [ "$(prop hil-rig@a ActiveState)" = active ] && [[ "$status" == *"cycling at"* ]]; then
    pass ready "active after $(((t1 - t0) / 1000000)) ms, STATUS=$status"
  else
    fail ready "ActiveState=$(prop hil-rig@a ActiveState) StatusText=$status"
  fi
else
  fail ready "systemctl start hil-rig@a failed: $(journal hil-rig@a | tail -5)"
fi
save_status hil-rig@a.service
if journal hil-rig@a | grep -q "READY=1 sent"; then
  pass journal_namespace "hil-rig@a logs in namespace hil ($(journal hil-rig@a | wc -l) lines)"
else
  fail journal_namespace "no 'READY=1 sent' in journalctl --namespace=hil -u hil-rig@a"
fi

# --- 2. No capabilities, yet SCHED_FIFO and mlockall through LimitRTPRIO=/LimitMEMLOCK= -------
pid=$(main_pid hil-rig@a)
if [ "$pid" -gt 0 ]; then
  ps -L -o tid,cls,rtprio,psr,comm -p "$pid" > "$out/threads-a.txt"
  fifo=$(awk '$2 == "FF" && $3 == 80' "$out/threads-a.txt" | wc -l)
  ping=$(awk '$2 == "FF" && $3 == 20' "$out/threads-a.txt" | wc -l)  # the watchdog ping thread
  locked=$(sed -n 's/^VmLck:\s*\([0-9]*\) kB/\1/p' "/proc/$pid/status")
  eff=$(cap_of "$pid" CapEff)
  if [ "$eff" -eq 0 ] && [ "$fifo" -ge 1 ] && [ "$ping" -eq 1 ] && [ "$locked" -gt 10000 ]; then
    pass rt_without_capabilities "CapEff=0, $fifo thread(s) SCHED_FIFO 80, the ping thread SCHED_FIFO 20, VmLck=$locked kB"
  else
    fail rt_without_capabilities "CapEff=$eff, SCHED_FIFO-80 threads=$fifo, SCHED_FIFO-20 threads=$ping, VmLck=$locked kB (see threads-a.txt)"
  fi
fi

# --- 3. The DUT child: no notify variables; no capabilities even when the rig has some --------
env_file=/var/lib/hil-rig/a-dut-env.txt
if [ -s "$env_file" ] && ! grep -qE '^(NOTIFY_SOCKET|WATCHDOG_PID|WATCHDOG_USEC)=' "$env_file"; then
  pass dut_environment "the DUT command's environment has no NOTIFY_SOCKET/WATCHDOG_*"
else
  fail dut_environment "$(grep -E '^(NOTIFY_SOCKET|WATCHDOG_)' "$env_file" 2>&1 | tr '\n' ' ')"
fi
systemctl start hil-rig@caps.service || fail dut_capabilities "hil-rig@caps did not start"
pid=$(main_pid hil-rig@caps)
caps_file=/var/lib/hil-rig/caps-dut-caps.txt
if [ "$pid" -gt 0 ] && [ -s "$caps_file" ]; then
  rig_amb=$(cap_of "$pid" CapAmb)
  dut_amb=$(printf '%d' "0x$(sed -n 's/^CapAmb:\t*//p' "$caps_file")")
  dut_eff=$(printf '%d' "0x$(sed -n 's/^CapEff:\t*//p' "$caps_file")")
  if [ "$rig_amb" -eq $((1 << 23)) ] && [ "$dut_amb" -eq 0 ] && [ "$dut_eff" -eq 0 ]; then
    pass dut_capabilities "rig CapAmb=cap_sys_nice (drop-in), its DUT CapAmb=0 CapEff=0"
  else
    fail dut_capabilities "rig CapAmb=$rig_amb, DUT CapAmb=$dut_amb CapEff=$dut_eff"
  fi
else
  fail dut_capabilities "no MainPID or no $caps_file"
fi
systemctl stop hil-rig@caps.service

# --- 4. SIGSTOP: the watchdog aborts the rig and systemd restarts it ---------------------------
pid=$(main_pid hil-rig@a)
restarts=$(prop hil-rig@a NRestarts)
kill -STOP "$pid"
if wait_prop hil-rig@a NRestarts 30 "^$((restarts + 1))$" && wait_prop hil-rig@a ActiveState 30 '^active$' &&
  journalctl --no-pager -u hil-rig@a | grep -q "Watchdog timeout"; then
  pass sigstop_watchdog "pid $pid stopped: 'Watchdog timeout', restarted as pid $(main_pid hil-rig@a)"
else
  fail sigstop_watchdog "NRestarts $restarts -> $(prop hil-rig@a NRestarts), state $(prop hil-rig@a ActiveState)"
fi

# --- 5. The sandbox: writes outside ReadWritePaths=, devices outside DeviceAllow= --------------
runuser -u hil -- sh -c 'echo control > /srv/hil-open/control' && control_write=ok || control_write=refused
systemctl start hil-rig@badwrite.service 2>/dev/null
# A configuration error (exit 2) is not restarted (RestartPreventExitStatus=).
if [ "$control_write" = ok ] && [ "$(prop hil-rig@badwrite ActiveState)" = failed ] &&
  [ "$(prop hil-rig@badwrite ExecMainStatus)" = 2 ] && [ "$(prop hil-rig@badwrite NRestarts)" = 0 ] &&
  journal hil-rig@badwrite | grep -q "Read-only file system"; then
  pass sandbox_write "user hil can write /srv/hil-open, the rig cannot (exit 2, not restarted): $(journal hil-rig@badwrite | grep -m1 'Read-only')"
else
  fail sandbox_write "control write $control_write; state $(prop hil-rig@badwrite ActiveState), exit $(prop hil-rig@badwrite ExecMainStatus), NRestarts $(prop hil-rig@badwrite NRestarts); $(journal hil-rig@badwrite | tail -3)"
fi
runuser -u hil -- sh -c 'exec 3< /dev/hil-test-rtc' && control_open=ok || control_open=refused
systemctl start hil-rig@baddev.service 2>/dev/null
if [ "$control_open" = ok ] && [ "$(prop hil-rig@baddev ActiveState)" != active ] &&
  journal hil-rig@baddev | grep -q "Operation not permitted"; then
  pass sandbox_device "user hil can open /dev/hil-test-rtc, the rig cannot: $(journal hil-rig@baddev | grep -m1 'not permitted')"
else
  fail sandbox_device "control open $control_open; state $(prop hil-rig@baddev ActiveState); $(journal hil-rig@baddev | tail -3)"
fi
systemctl stop hil-rig@baddev.service 2>/dev/null
systemctl reset-failed hil-rig@badwrite.service hil-rig@baddev.service 2>/dev/null

# --- 6. Two rigs on two CPUs for a minute: no restart; the soak guard while they run -----------
systemctl start hil-rig@b.service || fail two_rigs "hil-rig@b did not start"
ra=$(prop hil-rig@a NRestarts)
rb=$(prop hil-rig@b NRestarts)
systemctl start hil-soak@example.service 2>/dev/null
# systemd logs the skip as "Skipped due to 'exec-condition'"; ExecStart= never ran (no main PID
# was ever recorded) and no run folder was made.
skip_line=$(journalctl --no-pager -o cat -u hil-soak@example.service | grep -m1 "exec-condition")
if [ -n "$skip_line" ] && [ "$(prop hil-soak@example ExecMainStartTimestampMonotonic)" = 0 ] &&
  [ "$(prop hil-soak@example ActiveState)" != active ] && [ ! -d /var/lib/hil-rig/soak/example ]; then
  pass soak_guard_blocks "hil-soak@example not run while hil-rig@a/b run: '$skip_line' (Result=$(prop hil-soak@example Result))"
else
  fail soak_guard_blocks "Result=$(prop hil-soak@example Result) ActiveState=$(prop hil-soak@example ActiveState) ExecMainStart=$(prop hil-soak@example ExecMainStartTimestampMonotonic); $(journalctl --no-pager -o cat -u hil-soak@example.service | tail -4 | tr '\n' ' '); $(journal hil-soak@example | tail -3 | tr '\n' ' ')"
fi
sleep 60
ra2=$(prop hil-rig@a NRestarts)
rb2=$(prop hil-rig@b NRestarts)
stalls=$(journal hil-rig@a --since=-61s | grep -c "loop stalled"; journal hil-rig@b --since=-61s | grep -c "loop stalled")
if [ "$ra2" = "$ra" ] && [ "$rb2" = "$rb" ] && [ "$(prop hil-rig@a ActiveState)" = active ] &&
  [ "$(prop hil-rig@b ActiveState)" = active ]; then
  pass two_rigs "a (loop on CPU 1) and b (loop on CPU 0) side by side for 60 s: no restart; stall reports: $(echo $stalls)"
else
  fail two_rigs "NRestarts a $ra -> $ra2, b $rb -> $rb2; stall reports: $(echo $stalls)"
fi

# --- measured, not judged: a rig whose loop shares a CPU with one that stalls 1.5 s and then
# catches up (the restarts seen in an earlier guest run). c: 10 kHz plant, loop on CPU 1 like a.
ra=$(prop hil-rig@a NRestarts)
systemctl start hil-rig@c.service
sleep 12
say "MEASURE same_cpu_catch_up: a's NRestarts $ra -> $(prop hil-rig@a NRestarts) while c (same CPU) stalled 1.5 s and caught up; a logged: $(journal hil-rig@a --since=-13s | grep -E 'stall|cycling again' | tr '\n' ' ')"
journal hil-rig@c | grep -E 'stall|cycling again|overrun|late' | head -5 > "$out/same-cpu-c.txt"
systemctl stop hil-rig@c.service

# --- 7. SIGTERM: STOPPING, the final report in the journal, a clean exit ------------------------
systemctl stop hil-rig@b.service
if [ "$(prop hil-rig@b Result)" = success ] && journal hil-rig@b | grep -q "verdict" &&
  journal hil-rig@b | grep -q "signal 15 received"; then
  pass sigterm_final_report "$(journal hil-rig@b | grep -m1 'verdict')"
else
  fail sigterm_final_report "Result=$(prop hil-rig@b Result), ExecMainStatus=$(prop hil-rig@b ExecMainStatus)"
fi
systemctl stop hil-rig@a.service
save_status hil-rig@b.service

# --- 8. With no rig running the soak starts ------------------------------------------------------
systemctl start --no-block hil-soak@example.service
if wait_prop hil-soak@example ActiveState 20 '^activating$' && wait_prop hil-soak@example ExecMainPID 20 '^[1-9]'; then
  pass soak_guard_allows "hil-soak@example runs (pid $(prop hil-soak@example ExecMainPID)) when no rig is active"
else
  fail soak_guard_allows "ActiveState=$(prop hil-soak@example ActiveState) Result=$(prop hil-soak@example Result)"
fi
systemctl stop hil-soak@example.service

# --- 9. A 1.5 s loop stall is survived and logged ------------------------------------------------
systemctl start hil-rig@stall15.service
if wait_journal hil-rig@stall15 20 "cycling again after a stall" && sleep 3 &&
  [ "$(prop hil-rig@stall15 NRestarts)" = 0 ] && [ "$(prop hil-rig@stall15 ActiveState)" = active ]; then
  pass stall_1_5s "no restart; $(journal hil-rig@stall15 | grep -m1 'cycling again')"
else
  fail stall_1_5s "NRestarts=$(prop hil-rig@stall15 NRestarts) state=$(prop hil-rig@stall15 ActiveState); $(journal hil-rig@stall15 | grep -E 'stall|cycling' | tail -3)"
fi
systemctl stop hil-rig@stall15.service

# --- 10. A 3 s stall: killed by the watchdog and restarted, until the start limit ---------------
t0=$(date +%s)
systemctl start hil-rig@stall3.service
# After the 5th automatic restart systemd refuses the next start ("Start request repeated too
# quickly") and the unit stays failed; its Result stays that of the last failure ('watchdog').
start_limit_line() { journalctl --no-pager -o cat -u hil-rig@stall3.service | grep -m1 "repeated too quickly"; }
stall3_gave_up() { start_limit_line >/dev/null && prop_matches hil-rig@stall3 ActiveState '^failed$'; }
wait_for 150 stall3_gave_up
limit_line=$(start_limit_line)
n=$(journalctl --no-pager -u hil-rig@stall3 | grep -c "Watchdog timeout")
if [ -n "$limit_line" ] && [ "$(prop hil-rig@stall3 ActiveState)" = failed ] && [ "$n" -ge 5 ] &&
  [ "$(prop hil-rig@stall3 NRestarts)" = 5 ]; then
  pass stall_3s "$n watchdog kills, 5 restarts, then '$limit_line' after $(($(date +%s) - t0)) s (Result=$(prop hil-rig@stall3 Result))"
else
  fail stall_3s "state=$(prop hil-rig@stall3 ActiveState) Result=$(prop hil-rig@stall3 Result) NRestarts=$(prop hil-rig@stall3 NRestarts) watchdog kills $n; start limit: '${limit_line}'"
fi

# --- the record --------------------------------------------------------------------------------
journalctl --namespace=hil --no-pager -o short-monotonic > "$out/journal-hil.txt" 2>&1
journalctl -b --no-pager -o short-monotonic > "$out/journal-system.txt" 2>&1
say "checks done: $failures failed"
sync
say "ALL DONE verdict=$failures"
if [ "$failures" -eq 0 ]; then printf '\000' > /tmp/v; else printf '\001' > /tmp/v; fi
dd if=/tmp/v of=/dev/port bs=1 seek=244 count=1 2>/dev/null
systemctl poweroff --force --force
