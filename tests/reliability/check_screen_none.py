"""`lmp -screen none` (and its short form `-sc none`) runs an input that reads a mesh file, and prints the same
thermo rows as the run with `-screen /dev/null`. libliggghts 3.8 writes to rank 0's screen without checking it
while it reads a mesh (InputMeshTri::meshtrifile), so the stock binary ends such a run in a segmentation fault;
lmp_main.cpp gives LIGGGHTS /dev/null instead.
usage: python3 -m pytest check_screen_none.py   (environment: DSPILE_LMP)
"""
import os
import subprocess

import pytest

from dspile_checks import LMP, SRC, need, thermo_lines

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(SRC, 'tests', 'contact', 'data')


def thermo_of_run(tmp_path, screen_args):
    log = tmp_path / 'log.liggghts'
    cmd = [need(LMP, 'DSPILE_LMP'), '-in', os.path.join(HERE, 'in.mesh_wall'), '-var', 'datadir', DATA,
           '-log', str(log)] + screen_args
    r = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, errors='replace', timeout=120)
    assert r.returncode == 0, f'{" ".join(screen_args)}: exit {r.returncode}\n{r.stdout[-1500:]}\n{r.stderr[-1500:]}'
    return [l.split() for l in thermo_lines(log.read_text())]


@pytest.mark.parametrize('flag', ['-screen', '-sc'])
def test_screen_none_runs_a_mesh_input_like_dev_null(tmp_path, flag):
    (tmp_path / 'none').mkdir()
    (tmp_path / 'dev_null').mkdir()
    quiet = thermo_of_run(tmp_path / 'none', [flag, 'none'])
    reference = thermo_of_run(tmp_path / 'dev_null', ['-screen', '/dev/null'])
    assert len(reference) == 5 and quiet == reference, f'{len(quiet)} / {len(reference)} thermo rows'
