"""Reading ROS 2 .msg files (ros2/fdir_msgs/msg) and the project's IDL (idl/fdir_msgs.idl) into one
shape, [(type name, [(field, primitive, array length or None)])], and writing the DDS IDL a ROS 2
installation's rosidl would make of the .msg files (module fdir_msgs::msg::dds_, types Name_).

    msg_files.py dds-idl MSG_DIR OUT.idl     the DDS IDL of every MSG_DIR/*.msg (at build time)
"""
import os
import re
import sys

# .msg primitive -> IDL primitive (only those fdir_msgs uses; uint8 is how ROS 2 spells a char).
MSG_TO_IDL = {"int32": "long", "int64": "long long", "uint64": "unsigned long long", "float64": "double", "uint8": "octet"}
# IDL primitive -> .msg primitive, for the comparison with idl/fdir_msgs.idl.
IDL_TO_MSG = {"long": "int32", "long long": "int64", "unsigned long long": "uint64", "double": "float64", "char": "uint8"}


def read_msg(path):
    """[(field, primitive, length or None)] of one .msg file; refuses anything fdir_msgs does not use."""
    fields = []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            text = line.split("#", 1)[0].strip()
            if not text:
                continue
            m = re.match(r"([a-z0-9]+)(?:\[(\d+)\])? ([a-z][a-z0-9_]*)$", text)
            if not m or m.group(1) not in MSG_TO_IDL:
                raise ValueError("%s:%d: not a field of a primitive type fdir_msgs uses: %r" % (path, number, text))
            fields.append((m.group(3), m.group(1), int(m.group(2)) if m.group(2) else None))
    return fields


def read_msg_dir(directory):
    return [(name[:-4], read_msg(os.path.join(directory, name)))
            for name in sorted(os.listdir(directory)) if name.endswith(".msg")]


def read_idl(path):
    """[(struct, [(field, .msg primitive, length or None)])] of idl/fdir_msgs.idl, in file order."""
    with open(path) as f:
        text = re.sub(r"//[^\n]*", "", f.read())
    out = []
    for m in re.finditer(r"struct (\w+) \{(.*?)\};", text, re.S):
        fields = []
        for decl in filter(None, (d.strip() for d in m.group(2).split(";"))):
            d = re.match(r"((?:unsigned )?long long|long|double|char) (\w+)(?:\[(\d+)\])?$", decl)
            if not d:
                raise ValueError("%s: struct %s: cannot read %r" % (path, m.group(1), decl))
            fields.append((d.group(2), IDL_TO_MSG[d.group(1)], int(d.group(3)) if d.group(3) else None))
        out.append((m.group(1), fields))
    return out


def dds_idl(messages, package="fdir_msgs"):
    """The IDL rosidl_generator_dds_idl writes for these messages: what ROS 2's DDS layer puts on the wire."""
    lines = ["// Generated at build time by tests/ros2/msg_files.py from ros2/%s/msg/*.msg; not a source file." % package,
             "module %s { module msg { module dds_ {" % package]
    for name, fields in messages:
        lines.append("struct %s_ {" % name)
        for field, primitive, length in fields:
            lines.append("  %s %s%s;" % (MSG_TO_IDL[primitive], field, "[%d]" % length if length else ""))
        lines.append("};")
    lines.append("}; }; };")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    if len(sys.argv) != 4 or sys.argv[1] != "dds-idl":
        sys.exit(__doc__)
    with open(sys.argv[3], "w") as f:
        f.write(dds_idl(read_msg_dir(sys.argv[2])))
