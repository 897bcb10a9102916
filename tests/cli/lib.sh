# Shared helpers of the CLI test scripts (sourced, not run): BIN, SRC and TMP setup, running the
# binary with a time limit, and checks of exit code, message and files.
# Usage (from a test script): source "$(dirname -- "$0")/lib.sh" BINARY SOURCE_DIR
if [ $# -ne 2 ]; then
  echo "usage: $0 BINARY SOURCE_DIR" >&2
  exit 2
fi

abspath() { (cd "$(dirname -- "$1")" && printf '%s/%s\n' "$(pwd -P)" "$(basename -- "$1")"); }

BIN=$(abspath "$1") || { echo "cannot resolve binary $1" >&2; exit 2; }
SRC=$(cd -- "$2" && pwd -P) || { echo "cannot enter source dir $2" >&2; exit 2; }
[ -x "$BIN" ] || { echo "not an executable: $BIN" >&2; exit 2; }
TMP=$(mktemp -d "${TMPDIR:-/tmp}/pipeclimb-cli-tests.XXXXXX") || exit 2
trap 'rm -rf -- "$TMP"' EXIT
trap 'exit 130' INT TERM

PASS=0
FAIL=0
ok() { PASS=$((PASS + 1)); printf 'ok %s\n' "$1"; }
fail() { FAIL=$((FAIL + 1)); printf 'FAIL %s: %s\n' "$1" "$2"; }

# Per-invocation time limit, so a hang is reported as a failure instead of stalling ctest.
LIMIT=${PIPECLIMB_TEST_TIMEOUT:-120}
if command -v timeout >/dev/null 2>&1; then HAVE_TIMEOUT=1; else HAVE_TIMEOUT=0; fi

OUT="$TMP/stdout"
ERR="$TMP/stderr"
RC=0
LAST_LIMIT=$LIMIT
# run [-t SECONDS] ARGS...: runs the binary in SRC; sets RC, leaves stdout/stderr in $OUT/$ERR.
run() {
  local limit=$LIMIT
  if [ "$1" = "-t" ]; then limit=$2; shift 2; fi
  LAST_LIMIT=$limit
  if [ "$HAVE_TIMEOUT" = 1 ]; then
    (cd "$SRC" && exec timeout -k 5 "$limit" "$BIN" "$@") >"$OUT" 2>"$ERR" </dev/null
  else
    (cd "$SRC" && exec "$BIN" "$@") >"$OUT" 2>"$ERR" </dev/null
  fi
  RC=$?
}

# Describes an unexpected exit status (crash, time-out, or plain wrong code).
rc_why() { # expected
  if [ "$HAVE_TIMEOUT" = 1 ] && { [ "$RC" -eq 124 ] || [ "$RC" -eq 137 ]; }; then
    printf 'timed out (exit %s, limit %ss), expected exit %s' "$RC" "$LAST_LIMIT" "$1"
  elif [ "$RC" -gt 128 ]; then
    printf 'crashed with signal %s (exit %s), expected exit %s' "$((RC - 128))" "$RC" "$1"
  else
    printf 'exit %s, expected %s' "$RC" "$1"
  fi
}

stderr_flat() { tr '\n' ' ' <"$ERR" | sed 's/ *$//'; }
stderr_matches() { tr '\n' ' ' <"$ERR" | grep -Eq -- "$1"; }
short() { printf '%s' "$1" | cut -c1-400; }

# expect_err NAME EXIT REGEX [STDOUT_EMPTY(1|0)]: checks the last run.
expect_err() {
  local name=$1 code=$2 re=$3 empty=${4:-1}
  if [ "$RC" -ne "$code" ]; then
    fail "$name" "$(rc_why "$code"); stderr: $(short "$(stderr_flat)")"
  elif ! stderr_matches "$re"; then
    fail "$name" "stderr does not match /$re/; stderr: $(short "$(stderr_flat)")"
  elif [ "$empty" = 1 ] && [ -s "$OUT" ]; then
    fail "$name" "exit $code but stdout is not empty: $(short "$(head -c 400 "$OUT" | tr '\n' ' ')")"
  else
    ok "$name"
  fi
}

# A fresh empty directory under $TMP.
fresh_dir() { local d="$TMP/$1"; rm -rf -- "$d"; mkdir -p -- "$d"; printf '%s' "$d"; }
# "" if DIR is empty, else a list of what is in it.
dir_junk() { (cd "$1" && ls -A | tr '\n' ' ' | sed 's/ *$//'); }


# finish: prints the totals and exits 0 only when every case passed.
finish() {
  printf '%d passed, %d failed\n' "$PASS" "$FAIL"
  [ "$FAIL" -eq 0 ]
  exit $?
}
