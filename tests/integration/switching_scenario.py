"""The chapter-3 leader-follower scenario on a switching topology, for the
graph-switching integration tests: three undirected connected graphs (each
with a spanning tree rooted at the leader) that switch every 100 s, and an
'unchecked' graph without one that only an operator can name (and is refused)."""
import harness

GRAPHS = """topology:
  directed: false
  graphs:
    G1: {edges: [[0, 3], [0, 6], [1, 3], [1, 4], [1, 6], [2, 3], [2, 6], [3, 4], [3, 5]]}
    G2: {edges: [[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 6], [6, 1]]}
    G3: {edges: [[0, 2], [0, 5], [2, 1], [2, 4], [5, 3], [5, 6], [1, 6]]}
    cut: {edges: [[0, 1], [1, 2], [3, 4], [4, 5], [5, 6]], unchecked: true}
  schedule: [[0, G1], [100, G2], [200, G3]]
  period: 300
"""
CH3_TOPOLOGY = """topology:
  directed: false
  edges: [[0, 3], [0, 6], [1, 3], [1, 4], [1, 6], [2, 3], [2, 6], [3, 4], [3, 5]]
"""
# Switches over a 1000 s mission: every 100 s, G1 G2 G3 G1 ...
EXPECTED = [(100.0 * k, "G%d" % (k % 3 + 1)) for k in range(10)]


def text(schedule=None, **replacements):
    base = harness.scenario_text(**replacements)
    harness.check(CH3_TOPOLOGY in base, "test bug: the ch3 topology block changed")
    graphs = GRAPHS
    if schedule is not None:
        graphs = graphs.replace("  schedule: [[0, G1], [100, G2], [200, G3]]\n  period: 300\n", "  schedule: %s\n" % schedule)
    return base.replace(CH3_TOPOLOGY, graphs).replace("name: ch3-leader-follower", "name: ch3-switching")

