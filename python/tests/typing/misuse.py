# SPDX-License-Identifier: MIT
# Calls the types must refuse (tests/test_typing.py): mypy reports one error per marked line.
import ltsg

sc = ltsg.load_scenario("leo.toml")
ltsg.simulate(sc, governor="tsg", seed="1")  # E: seed is an int
ltsg.simulate(sc, governor="tsg").summary.append(1)  # E: summary is a dict
ltsg.frames.calendar_after("2027-01-01T00:00:00 UTC", "10 s")  # E: elapsed_s is a float
ltsg.campaign(sc, runs=2.5)  # E: runs is an int
ltsg.read_oem(42)  # E: a path
