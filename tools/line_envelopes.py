"""Envelopes of a list of (alpha_s, B1, V) lines: every collective window with a steady periodic
solution by the seed's criteria (rotor_fmu.periodic.lines; ``rotor-fmu envelope`` is the same
command in the package's command line).

    .venv/bin/python tools/line_envelopes.py --lines sweeps/seed_claim_lines.toml --out out/claims
    .venv/bin/python tools/line_envelopes.py --lines programme --out out/programme --seed-inertia-factor 0.1

Kept so that the commands recorded in the committed envelopes' metadata run as they were written.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from rotor_fmu.periodic.lines import (  # noqa: E402,F401  (the tool's API, as before)
    PROGRAMME_FILE,
    WINDOW_COLUMNS,
    line_key,
    load_lines,
    main,
    periodic_sources_sha256,
    programme_lines,
    run_line,
    run_lines,
    window_rows,
)

if __name__ == "__main__":
    sys.exit(main())
