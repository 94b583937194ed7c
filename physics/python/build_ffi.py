#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Writes the C source of the Python extension amphibox._amphibox with cffi
# (out-of-line API mode): the declarations are amphibox_py.h's own, read
# from the header, so the binding cannot drift from it. CMake compiles the
# source with the header and links it to libamph_physics.so.
#
#   build_ffi.py HEADER OUT.c
import re
import sys

import cffi


def declarations(header):
    text = open(header, encoding="utf-8").read()
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    text = re.sub(r"//[^\n]*", "", text)
    keep = []
    for line in text.splitlines():
        s = line.strip()
        if s.startswith("#") and not re.match(r"#define\s+\w+\s+\d+\s*$", s):
            continue
        keep.append(line)
    return "\n".join(keep)


def main():
    header, out = sys.argv[1], sys.argv[2]
    ffi = cffi.FFI()
    ffi.cdef(declarations(header))
    ffi.set_source("amphibox._amphibox", '#include "amphibox_py.h"\n')
    ffi.emit_c_code(out)


if __name__ == "__main__":
    main()
