#!/usr/bin/env python3
"""deploy/systemd/ugv-node@.service is a unit systemd accepts, restarts a failed
role, and runs the command line the README shows.

  systemd_units_test.py REPO_ROOT BUILD_DIR

1. `systemd-analyze verify` on an instance of the template (its ExecStart
   pointed at this checkout, as /opt/ugv is not here) reports nothing; where
   systemd-analyze is missing this step is reported as not run.
2. Restart=on-failure, the environment files, ExecStart through run_node.sh.
3. ExecStart expanded as systemd does (%i the instance; ${VAR} one word,
   $VAR split on whitespace, both from deploy/systemd/ugv.env) for the
   sensor is the command line the README gives for it.
4. That command line, with this checkout's paths and a profile that does not
   exist, reaches ugv_sensor's parser: exit 2 naming --profile (every other
   argument was accepted).
"""
import pathlib
import re
import shlex
import shutil
import subprocess
import sys
import tempfile

repo = pathlib.Path(sys.argv[1])
build = pathlib.Path(sys.argv[2])
unit_path = repo / "deploy/systemd/ugv-node@.service"
env_path = repo / "deploy/systemd/ugv.env"
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)


def unit_keys(text):
    """(section, key) -> list of values, in order."""
    keys, section = {}, None
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        if line.startswith("["):
            section = line.strip("[]")
            continue
        key, _, value = line.partition("=")
        keys.setdefault((section, key), []).append(value)
    return keys


def environment(text):
    env = {}
    for line in text.splitlines():
        line = line.strip()
        if line and not line.startswith("#"):
            key, _, value = line.partition("=")
            env[key] = value
    return env


def expand(exec_start, instance, env):
    """systemd's expansion of a command line (systemd.service, "Command lines")."""
    words = []
    for word in exec_start.replace("%i", instance).split():
        whole = re.fullmatch(r"\$\{(\w+)\}", word)
        split = re.fullmatch(r"\$(\w+)", word)
        if whole:
            words.append(env.get(whole.group(1), ""))
        elif split:
            words.extend(env.get(split.group(1), "").split())
        else:
            words.append(re.sub(r"\$\{(\w+)\}", lambda m: env.get(m.group(1), ""), word))
    return words


unit_text = unit_path.read_text()
keys = unit_keys(unit_text)
env = environment(env_path.read_text())

# 1. systemd's own parser.
analyze = shutil.which("systemd-analyze")
if analyze:
    with tempfile.TemporaryDirectory() as tmp:
        instance = pathlib.Path(tmp) / "ugv-node@sensor.service"
        instance.write_text(unit_text.replace("/opt/ugv/deploy/", f"{repo}/deploy/"))
        result = subprocess.run([analyze, "verify", str(instance)], capture_output=True, text=True)
        report = (result.stdout + result.stderr).strip()
        check(result.returncode == 0 and not report, f"systemd-analyze verify: exit {result.returncode}: {report}")
        print(f"systemd-analyze verify: exit {result.returncode}, {len(report)} characters of complaints")
else:
    print("systemd-analyze not found: the unit's keys are checked, not systemd's parse")

# 2. The keys that make it a supervisor of one role.
check(keys.get(("Service", "Restart")) == ["on-failure"], f"Restart: {keys.get(('Service', 'Restart'))}")
check("/etc/ugv/ugv.env" in keys.get(("Service", "EnvironmentFile"), []), "no EnvironmentFile=/etc/ugv/ugv.env")
exec_start = keys.get(("Service", "ExecStart"), [""])
check(len(exec_start) == 1, f"ExecStart given {len(exec_start)} times")
words = expand(exec_start[0], "sensor", env)
check(words[:2] == ["/opt/ugv/deploy/run_node.sh", "sensor"], f"ExecStart does not run run_node.sh ROLE: {words}")
for stop in ("2", "4", "5"):
    check(stop in keys.get(("Service", "RestartPreventExitStatus"), [""])[0].split(),
          f"exit {stop} would be restarted")

# 3. The README's command line for the sensor.
readme = (repo / "README.md").read_text()
shown = [line.strip() for line in readme.splitlines() if line.strip().startswith("/opt/ugv/deploy/run_node.sh sensor")]
check(len(shown) == 1, f"the README shows {len(shown)} run_node.sh command lines for the sensor's unit")
if shown:
    check(shlex.split(shown[0]) == words, f"README: {shown[0]}\nunit:   {' '.join(words)}")

# 4. The command line is one run_node.sh and ugv_sensor accept.
local = [w.replace("/opt/ugv/build", str(build)).replace("/opt/ugv/", f"{repo}/") for w in words]
with tempfile.TemporaryDirectory() as tmp:
    missing_profile = f"{tmp}/no_such_profile.xml"
    local = [missing_profile if w == env["UGV_PROFILE"] else w for w in local]
    local = [f"{tmp}/out" if w == env["UGV_OUT"] else w for w in local]
    result = subprocess.run(local, capture_output=True, text=True, timeout=30,
                            env={"UGV_BUILD_DIR": str(build), "PATH": "/usr/bin:/bin"})
    output = result.stdout + result.stderr
    check(result.returncode == 2 and "--profile" in output and missing_profile in output,
          f"{' '.join(local)}: exit {result.returncode}: {output}")

for failure in failures:
    print(f"FAILED: {failure}", file=sys.stderr)
if not failures:
    print(f"PASSED: ugv-node@sensor runs: {' '.join(words)}")
sys.exit(1 if failures else 0)
