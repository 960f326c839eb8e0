"""`snakemake --lint`, failing on every finding but one answered here.

Answered: "Specify a conda environment or container for each rule".  Every rule names
the one conda environment workflow/envs/nlsph.yaml (the versions of requirements.lock,
docs/environment.md), so the finding is not raised; should a rule lose it, a container
per rule would pin nothing more than the lock.  Any other lint fails `make lint`.
"""
import re
import subprocess
import sys
from pathlib import Path

ANSWERED = ("Specify a conda environment or container for each rule.",)
snakemake = Path(sys.executable).with_name("snakemake")
out = subprocess.run([str(snakemake), "--lint"], capture_output=True, text=True,
                     cwd=Path(__file__).resolve().parents[2])
text = out.stdout + out.stderr
findings = re.findall(r"^\s+\* (.+?):?$", text, flags=re.M)
other = [f for f in findings if not any(f.startswith(a.rstrip(".")) for a in ANSWERED)]
if other:
    print(text)
    sys.exit(f"snakemake --lint: {len(other)} finding(s) not answered: {sorted(set(other))}")
print(f"snakemake --lint: {len(findings)} finding(s), all answered (conda/container: see {__file__})")
