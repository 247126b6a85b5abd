"""Fast DDS shared-memory clean-up for the project's DDS tests and benchmarks
(imported by tests/dds/dds_loopback_test.py and tools/bench_common.py, which
the benchmark scripts share)."""
import os
import subprocess


def shm_clean(domain):
    """`fastdds shm clean`, then the port files of this test's domain that it
    leaves (a sender re-creates the port of a participant that has just gone;
    such a file has no "_el" lock file, so the tool does not see it), when no
    process maps them."""
    try:
        subprocess.run(["fastdds", "shm", "clean"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    except OSError:  # fastdds-tools not installed: the file sweep below still runs
        pass
    first = 7400 + 250 * domain
    ports = ["fastrtps_port%d" % p for p in range(first, first + 250)]
    present = [p for p in ports if os.path.exists(os.path.join("/dev/shm", p))]
    if not present:
        return
    mapped = set()
    for pid in os.listdir("/proc"):
        if pid.isdigit():
            try:
                with open("/proc/%s/maps" % pid) as f:
                    for line in f:
                        if "/dev/shm/fastrtps_port" in line:
                            mapped.add(line.rsplit("/", 1)[-1].strip())
            except OSError:
                pass
    for p in present:
        if p in mapped or os.path.exists(os.path.join("/dev/shm", p + "_el")):
            continue
        for f in (p, "sem." + p + "_mutex"):
            try:
                os.remove(os.path.join("/dev/shm", f))
            except OSError:
                pass
