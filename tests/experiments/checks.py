"""What the check_*.py drivers share: expect() prints one line per check
and keeps the ones that failed; finish() lists those and exits 1 if there
are any, else 0."""
import sys

failures = []


def expect(ok, what):
    print("%s  %s" % ("ok  " if ok else "FAIL", what), flush=True)
    if not ok:
        failures.append(what)


def finish():
    if failures:
        print("%d check(s) failed:\n  %s" % (len(failures), "\n  ".join(failures)))
    sys.exit(1 if failures else 0)
