"""The ROS 2 message package ros2/fdir_msgs lists every type of idl/fdir_msgs.idl, field for field:
same order, same primitive widths, same array lengths, same names (lower case: ROS 2 allows no
other, so the IDL's P and K are p and k). CDR carries no field names, so this is what makes a ROS 2
node read the team's samples right. package.xml and CMakeLists.txt name every .msg file and the
project's version.

    test_msg_matches_idl.py REPO
"""
import os
import re
import sys

import msg_files


def main(repo):
    failures = []
    idl = msg_files.read_idl(os.path.join(repo, "idl", "fdir_msgs.idl"))
    msg_dir = os.path.join(repo, "ros2", "fdir_msgs", "msg")
    msgs = dict(msg_files.read_msg_dir(msg_dir))
    if sorted(msgs) != sorted(name for name, _ in idl):
        failures.append("types: .msg files %s, IDL structs %s" % (sorted(msgs), sorted(name for name, _ in idl)))
    for name, fields in idl:
        got = msgs.get(name)
        if got is None:
            continue
        want = [(field.lower(), primitive, length) for field, primitive, length in fields]
        if got != want:
            for i, (g, w) in enumerate(zip(got + [None] * len(want), want + [None] * len(got))):
                if g != w:
                    failures.append("%s.msg field %d: %s, the IDL has %s" % (name, i + 1, g, w))
                    break
    with open(os.path.join(repo, "ros2", "fdir_msgs", "CMakeLists.txt")) as f:
        listed = re.findall(r"msg/(\w+)\.msg", f.read())
    if sorted(listed) != sorted(msgs):
        failures.append("ros2/fdir_msgs/CMakeLists.txt lists %s, msg/ has %s" % (sorted(listed), sorted(msgs)))
    with open(os.path.join(repo, "VERSION")) as f:
        version = f.readline().strip()
    with open(os.path.join(repo, "ros2", "fdir_msgs", "package.xml")) as f:
        if "<version>%s</version>" % version not in f.read():
            failures.append("ros2/fdir_msgs/package.xml: <version> is not the project's %s" % version)
    for failure in failures:
        print("FAIL: " + failure)
    print("%d types, every field matches" % len(idl) if not failures else "%d failure(s)" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
