"""scripts/resume_point.py on checkpoint folders made by hand (doc/checkpoints.md): which checkpoint it takes and
what it writes, against the files the test laid out. No simulation runs.

- a folder with the preparation's checkpoints only: the newest restart whose step lies in a logged run is taken
  (a newer one outside every logged run is not), `--lmp-vars` prints `-var resume_prep S`, and
  prep_resume_S.in holds that run's last step and loop state; of two logged lines of the same run (a resumed
  preparation logs it again) the later one counts;
- a checkpoint in the confinement: stage 2 with the increment, the top wall's state and the first step;
- the loading's checkpoints newer than preparation.settings win (`-var resume S`, the CSVs cut at S); older ones
  are an earlier run's and are passed over;
- nothing complete: exit status 2 with a message naming the folder.
usage: python3 -m pytest check_resume_point.py   (environment: DSPILE_SOURCE_DIR)
"""
import os
import subprocess
import sys

from dspile_checks import SRC

RESUME_POINT = os.path.join(SRC, 'scripts', 'resume_point.py')
RUNS = """# first_step last_step stage increment prep_size top_homothetic ps0
4002 4502 growth 1 0.69286575659995897 0 0
4502 5002 growth 2 0.69609128716980795 0 0
5002 5502 growth 3 0.5 0 0
5002 5502 growth 3 0.69933183370394503 0 0
5502 15502 confinement 1 0 0 5502
15502 25502 confinement 2 0 1 5502
"""


def lay_out(tmp_path, restarts, loading_age=None):
    """OUT/checkpoint with the runs' log, preparation.settings and empty restart files of these steps; with
    loading_age (seconds, + newer / - older than preparation.settings) also the loading's files"""
    out = tmp_path / 'out'
    ck = out / 'checkpoint'
    ck.mkdir(parents=True)
    (ck / 'prep_runs.txt').write_text(RUNS)
    (ck / 'preparation.settings').write_text('N 2000\n')
    for prefix, step in restarts:
        (ck / f'{prefix}_{step}.restart').write_text('')
    if loading_age is not None:
        for f in ('loading.vars', 'loading.settings'):
            (ck / f).write_text('')
        t = os.path.getmtime(ck / 'preparation.settings') + loading_age
        os.utime(ck / 'loading.settings', (t, t))
    return str(out)


def resume_point(out, *opts):
    r = subprocess.run([sys.executable, RESUME_POINT, *opts, out], capture_output=True, text=True)
    return r.returncode, r.stdout.strip(), r.stderr


def assert_resume_file(out, step, lines):
    """OUT/checkpoint/prep_resume_STEP.in holds every one of these lines"""
    text = open(os.path.join(out, 'checkpoint', f'prep_resume_{step}.in')).read()
    missing = [l for l in lines if l + '\n' not in text]
    assert not missing, f'{missing} not in prep_resume_{step}.in:\n{text}'


def test_growth_checkpoint(tmp_path):
    # 30000 lies in no logged run (a log cut short): 5400 is the newest usable one
    out = lay_out(tmp_path, [('prep', 4800), ('prep', 5400), ('prep', 30000)])
    rc, said, err = resume_point(out, '--lmp-vars')
    assert rc == 0 and said == '-var resume_prep 5400', (rc, said, err)
    assert_resume_file(out, 5400, ['variable prep_stage equal 1', 'variable prep_resume_to equal 5502',
                                   'variable prep_grow_to equal 5502', 'variable prep_gi equal 3',
                                   'variable prep_size equal 0.69933183370394503'])
    assert resume_point(out)[1] == '5400'


def test_confinement_checkpoint(tmp_path):
    out = lay_out(tmp_path, [('prep', 5400), ('prep', 20000)])
    rc, said, err = resume_point(out, '--lmp-vars')
    assert rc == 0 and said == '-var resume_prep 20000', (rc, said, err)
    assert_resume_file(out, 20000, ['variable prep_stage equal 2', 'variable prep_resume_to equal 25502',
                                    'variable prep_resume_i equal 2', 'variable prep_resume_top equal 1',
                                    'variable prep_resume_ps0 equal 5502'])


def test_loading_checkpoint_of_this_run_wins(tmp_path):
    out = lay_out(tmp_path, [('prep', 20000), ('hload', 27000), ('hload', 30000)], loading_age=+5.0)
    with open(os.path.join(out, 'load_displacement.csv'), 'w') as f:
        f.write('step,load_N\n26000,1.0\n28000,2.0\n30000,3.0\n32000,4.0\n')
    rc, said, err = resume_point(out, '--lmp-vars')
    assert rc == 0 and said == '-var resume 30000', (rc, said, err)
    assert open(os.path.join(out, 'load_displacement.csv')).read() == 'step,load_N\n26000,1.0\n28000,2.0\n30000,3.0'


def test_an_earlier_runs_loading_is_passed_over(tmp_path):
    out = lay_out(tmp_path, [('prep', 20000), ('hload', 27000), ('hload', 30000)], loading_age=-5.0)
    rc, said, err = resume_point(out, '--lmp-vars')
    assert rc == 0 and said == '-var resume_prep 20000', (rc, said, err)


def test_nothing_complete(tmp_path):
    out = lay_out(tmp_path, [('prep', 30000)])   # in no logged run
    rc, said, err = resume_point(out)
    assert rc == 2 and said == '' and 'no complete checkpoint in ' + os.path.join(out, 'checkpoint') in err, \
        (rc, said, err)
