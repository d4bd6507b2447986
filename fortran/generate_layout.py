"""Write the Fortran module `layout` from the one table, python/sphflume/layout.py
(run by meson at build time: python generate_layout.py LAYOUT_PY OUTPUT)."""
import importlib.util
import sys
from pathlib import Path


def main() -> None:
    table, output = Path(sys.argv[1]), Path(sys.argv[2])
    spec = importlib.util.spec_from_file_location("sphflume_layout_table", table)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    output.write_text(module.fortran_module())


if __name__ == "__main__":
    main()
