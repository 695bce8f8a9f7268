#!/usr/bin/python3
"""Counts test cases from the gtest XML files under a colcon build folder.

A ctest entry that failed without writing its XML (a crash, a timeout) counts as one failed
case, so a dead test executable can never be reported as green. Prints "N passed, N failed"
alone on the last line; exits 1 if anything failed or nothing ran.
"""
import pathlib
import sys
import xml.etree.ElementTree as ET


def main(build: pathlib.Path) -> int:
    passed = failed = 0
    reported = set()
    for xml in sorted(build.glob("*/test_results/**/*.xml")):
        reported.add(xml.name.split(".")[0])
        try:
            root = ET.parse(xml).getroot()
        except ET.ParseError as err:
            print(f"{xml}: unreadable test report ({err})", file=sys.stderr)
            failed += 1
            continue
        for case in root.iter("testcase"):
            if case.get("status") == "notrun" or case.find("skipped") is not None:
                continue
            if case.find("failure") is not None or case.find("error") is not None:
                failed += 1
            else:
                passed += 1
    # LastTestsFailed.log, and LastTestsFailed.parallel.log kept by tools/test from its first
    # run (not ctest's timestamped LastTestsFailed_<date>.log of older runs).
    logs = [log for name in ("LastTestsFailed.log", "LastTestsFailed.parallel.log")
            for log in build.glob("*/Testing/Temporary/" + name)]
    for log in sorted(logs):
        for line in log.read_text().splitlines():
            name = line.split(":", 1)[-1].strip()
            if name and name not in reported:
                print(f"{log.parent.parent.parent.name}: {name} died without a report", file=sys.stderr)
                failed += 1
    print(f"{passed} passed, {failed} failed")
    return 1 if failed or passed == 0 else 0


if __name__ == "__main__":
    sys.exit(main(pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "build")))
