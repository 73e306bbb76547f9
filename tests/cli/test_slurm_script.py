"""docker/slurm_resume.sbatch, run here without SLURM or Apptainer.

Stand-ins: `srun` runs this venv's mpiexec with the same number of ranks, `apptainer exec
IMAGE CMD...` runs CMD, `scontrol requeue JOB` records the call. The rest is real: the
script, its signal trap, softfoam on 2 ranks. The script gets SIGTERM (as from
`--signal=B:TERM@300`) during the second hold level: it must stop with 143 and requeue the
job; started again, it must resume the run to the end.
"""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).parents[2]
SCRIPT = ROOT / "docker" / "slurm_resume.sbatch"


def _stand_ins(tmp_path: Path) -> dict:
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    mpiexec = Path(sys.prefix) / "bin" / "mpiexec"
    scripts = {
        # srun --mpi=pmi2 -n N CMD... -> mpiexec -n N CMD...
        "srun": f'#!/bin/bash\nshift\nexec "{mpiexec}" "$@"\n',
        "apptainer": '#!/bin/bash\n[ "$1" = exec ] || exit 9\nshift 2\nexec "$@"\n',
        "scontrol": f'#!/bin/bash\necho "$*" >> "{tmp_path}/scontrol.calls"\n',
    }
    for name, text in scripts.items():
        (bin_dir / name).write_text(text)
        (bin_dir / name).chmod(0o755)
    env = {
        **os.environ,
        "PATH": f"{bin_dir}:{Path(sys.executable).parent}:{os.environ['PATH']}",
        "SLURM_NTASKS": "2",
        "SLURM_JOB_ID": "4711",
        "OUT": "out",
        "MESHES": "meshes",
        "CASE": "case.yaml",
        "IMAGE": "softfoam.sif",
    }
    env.pop("LAUNCH", None)
    return env


@pytest.mark.slow
@pytest.mark.skipif(
    not (Path(sys.prefix) / "bin" / "mpiexec").exists(),
    reason="no mpiexec in this venv (the mpich wheel puts one there)",
)
def test_a_time_limit_signal_requeues_and_the_next_start_resumes(tmp_path):
    case = yaml.safe_load((ROOT / "tests" / "cases" / "tiny_strip.yaml").read_text())
    case["loading"]["hold_stretches"] = [1.8, 2.3]
    (tmp_path / "case.yaml").write_text(yaml.safe_dump(case))
    env = _stand_ins(tmp_path)
    summary = tmp_path / "out" / "summary.json"

    job = subprocess.Popen(
        ["bash", str(SCRIPT)],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and job.poll() is None:  # until level 0 is done
        try:
            if len(json.loads(summary.read_text())["levels"]) >= 1:
                break
        except (OSError, ValueError, KeyError):
            pass
        time.sleep(0.5)
    assert job.poll() is None, f"the job ended before its second level:\n{job.stdout.read()}"
    job.send_signal(signal.SIGTERM)
    out, _ = job.communicate(timeout=300)
    assert job.returncode == 143, out
    assert "requeueing job 4711" in out
    assert (tmp_path / "scontrol.calls").read_text() == "requeue 4711\n"
    stopped = json.loads(summary.read_text())
    assert stopped["status"] == "interrupted" and len(stopped["levels"]) == 1
    assert list((tmp_path / "meshes").glob("*.msh")), "the mesh cache is not MESHES"

    again = subprocess.run(
        ["bash", str(SCRIPT)], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600
    )
    assert again.returncode == 0, again.stdout + again.stderr
    done = json.loads(summary.read_text())
    assert done["status"] == "done" and len(done["levels"]) == 2 and done["ranks"] == 2
    assert (tmp_path / "scontrol.calls").read_text() == "requeue 4711\n"  # not again
    assert "resum" in (tmp_path / "out.log").read_text().lower()
