"""Chapter 4 through the runtime on a mixed team (even ids on Cyclone DDS, odd on Fast DDS):
scenario 2 (faults at 25 s, oracle report at 30 s, geometric re-design) recovers -- every
follower's surge within 10 % of the leader's at the end -- and scenario 1 (no re-design)
stays outside the criterion with its tracking errors growing. Missions shortened to 60 s
(the reference is at 1.5 m/s from 50 s: the leader moves well away from rest)."""
import harness
from ch4_measures import surge_error


def xi_norm(rows, vid, t):
    r = min(rows[vid], key=lambda r: abs(r["t"] - t))
    return sum(r["e%d" % k] ** 2 for k in range(1, 5)) ** 0.5


def test(domain, tmp):
    # A control period beyond the sampled-data limit of the design (0.0153 s) is refused before start.
    bad = harness.write_scenario(tmp, harness.scenario_text("ch4/s2_reconfiguration.yaml", control_period="0.02"), "bad.yaml")
    rc, _, log = harness.run(bad, tmp + "/bad", domain)
    harness.check(rc == 2 and "too long" in log and "0.0152" in log, "h = 0.02 s was not refused with its reason (exit %d):\n%s" % (rc, log))
    harness.check(not harness.processes_of_domain(domain), "processes started for a refused design")
    s2 = harness.write_scenario(tmp, harness.scenario_text("ch4/s2_reconfiguration.yaml", duration="60.0"), "s2.yaml")
    rc, summary, log = harness.run(s2, tmp + "/s2", domain, dds="mixed")
    harness.check(rc == 0, "scenario 2 exited %d:\n%s" % (rc, log))
    recs = [r for r in summary.get("reconfigurations", []) if r.get("status") == "certified"]
    harness.check({r.get("vehicle") for r in recs} >= {1, 2}, "followers 1 and 2 did not both re-design: %s" % recs)
    rows = harness.read_trajectory(tmp + "/s2")
    leader_max = max(r["x1"] for r in rows[0])
    harness.check(leader_max > 1.4, "the leader did not follow the 1.5 m/s reference (max surge %.3g)" % leader_max)
    err2 = surge_error(rows, 55.0)
    harness.check(err2 < 0.10, "scenario 2 did not recover: surge error %.3g over [55, 60] s" % err2)

    s1 = harness.write_scenario(tmp, harness.scenario_text("ch4/s1_no_reconfiguration.yaml", duration="60.0"), "s1.yaml")
    rc, summary1, log = harness.run(s1, tmp + "/s1", domain, dds="mixed")
    harness.check(rc in (0, 3), "scenario 1 exited %d:\n%s" % (rc, log))
    rows1 = harness.read_trajectory(tmp + "/s1")
    err1 = surge_error(rows1, 55.0)
    growth = xi_norm(rows1, 2, 59.0) / max(xi_norm(rows1, 2, 40.0), 1e-12)
    harness.check(err1 >= 0.10, "scenario 1 met the criterion without a re-design: surge error %.3g" % err1)
    harness.check(growth > 2.0, "scenario 1: follower 2's tracking error did not grow (x%.3g from 40 to 59 s)" % growth)
    print("scenario 2 surge error %.4g (recovered); scenario 1 %.4g, follower 2 |xi| x%.3g from 40 to 59 s"
          % (err2, err1, growth))


if __name__ == "__main__":
    harness.main(test)
