#!/usr/bin/env bash
# Runs every cargo fuzz target of fuzz/ (our parsers, cfdem_vof::fuzzing) for RUNS
# executions each (default 1e7), or for FUZZ_SECONDS seconds each when that is set, one
# after the other, and prints a table: target, executions, seconds, crashes, hangs.
# Not a CI job (1e7 executions take minutes to an hour per target on one core).
#
# Usage: benchmarks/fuzz.sh [RUNS [TARGET...]]      e.g. benchmarks/fuzz.sh 1000000 keypath
#        FUZZ_SECONDS=300 benchmarks/fuzz.sh
#
# Needs cargo-fuzz (`cargo install cargo-fuzz`) and a nightly toolchain (`rustup toolchain
# install nightly`); builds with the address sanitizer, needs no OpenFOAM or LIGGGHTS at run
# time. Seeds: fuzz/corpus/TARGET/ and fuzz/regressions/TARGET/ (read only); the inputs the
# fuzzer adds go to fuzz/target/corpus/TARGET/ (kept between runs, not in git), crash and
# hang inputs to fuzz/artifacts/TARGET/. A crash stops that target's run (libFuzzer's
# default), so "crashes" is 0 or 1 per run; the input is in the artifacts folder, and
# `cargo +nightly fuzz fmt TARGET FILE` or running the target on it shows what it does.
# Each input may take at most FUZZ_TIMEOUT seconds (default 10) before it counts as a hang.
set -euo pipefail
cd "$(dirname "$0")/.."
export WM_PROJECT_DIR="${WM_PROJECT_DIR:-/usr/share/openfoam}"
runs="${1:-10000000}"
shift || true
timeout_s="${FUZZ_TIMEOUT:-10}"
toolchain="${FUZZ_TOOLCHAIN:-nightly}"

if ! cargo fuzz --help >/dev/null 2>&1; then
    echo "cargo-fuzz not found: install it with \`cargo install cargo-fuzz\`" >&2
    exit 1
fi
if ! rustup run "$toolchain" rustc --version >/dev/null 2>&1; then
    echo "no $toolchain toolchain: install it with \`rustup toolchain install $toolchain\`" >&2
    exit 1
fi

fuzz() { nice -n 15 cargo "+$toolchain" fuzz "$@"; }
log_dir=fuzz/target/logs
mkdir -p "$log_dir"
if ! fuzz build >"$log_dir/build.log" 2>&1; then
    cat "$log_dir/build.log" >&2
    exit 1
fi
if [ "$#" -gt 0 ]; then targets=("$@"); else mapfile -t targets < <(fuzz list); fi

if [ -n "${FUZZ_SECONDS:-}" ]; then limit=(-max_total_time="$FUZZ_SECONDS"); else limit=(-runs="$runs"); fi
status=0
rows=()
for t in "${targets[@]}"; do
    work=fuzz/target/corpus/$t
    artifacts=fuzz/artifacts/$t
    mkdir -p "$work" "$artifacts" "fuzz/regressions/$t"
    before=$(find "$artifacts" -type f | wc -l)
    start=$(date +%s)
    rc=0
    fuzz run "$t" "$work" "fuzz/corpus/$t" "fuzz/regressions/$t" -- \
        "${limit[@]}" -timeout="$timeout_s" -print_final_stats=1 \
        >"$log_dir/$t.log" 2>&1 || rc=$?
    seconds=$(($(date +%s) - start))
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log_dir/$t.log" | tail -n 1)
    new=$(find "$artifacts" -type f -newermt "@$start" | sed 's|.*/||')
    crashes=$(grep -cE '^(crash|oom|leak)-' <<<"$new" || true)
    hangs=$(grep -cE '^timeout-' <<<"$new" || true)
    if [ "$rc" -ne 0 ]; then
        status=1
        if [ "$crashes" -eq 0 ] && [ "$hangs" -eq 0 ]; then
            crashes="? (exit $rc, see $log_dir/$t.log)"
        fi
    fi
    rows+=("$(printf '| %s | %s | %s | %s | %s |' "$t" "${execs:-?}" "$seconds" "$crashes" "$hangs")")
    [ "$(find "$artifacts" -type f | wc -l)" -gt "$before" ] && echo "$t: new artifacts in $artifacts/" >&2
done

echo "| target | executions | seconds | crashes | hangs |"
echo "| --- | --- | --- | --- | --- |"
printf '%s\n' "${rows[@]}"
exit "$status"
