"""Shared pieces of the scripted regression tests (tests/*/run_*.py).

The programs under test come from the environment CTest gives every test (tests/support/DspileTesting.cmake):
DSPILE_LMP, DSPILE_SHELLFE, DSPILE_SOURCE_DIR, DSPILE_MPIEXEC. `check` prints one ok/FAIL line per assertion and
records the failures; `exit_code()` is the script's exit status. `run` runs a command with a guard time, so that
a hanging run fails the test instead of stalling CTest. `vtk_array` reads a Float64 array of a VTK XML file as the
VTK library writes it (binary, base64, raw or zlib-compressed), for the .vtu/.vtp outputs.

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'support'))
    from dspile_checks import LMP, MPIEXEC, check, exit_code, run
"""
import base64
import os
import shlex
import struct
import subprocess
import time
import zlib

LMP = os.environ.get('DSPILE_LMP')
SHELLFE = os.environ.get('DSPILE_SHELLFE')
SRC = os.environ.get('DSPILE_SOURCE_DIR')
MPIEXEC = shlex.split(os.environ.get('DSPILE_MPIEXEC', 'mpirun --oversubscribe'))

failures = []


def check(name, cond, detail=''):
    print(('ok   ' if cond else 'FAIL ') + name + ('' if cond else ': ' + detail))
    if not cond:
        failures.append(name)


def exit_code():
    return 1 if failures else 0


def run(cmd, cwd, guard, env=None):
    """Runs cmd in cwd; returns (exit code, or None if it ran longer than guard seconds; stdout + stderr; seconds)."""
    t0 = time.time()
    try:
        r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, errors='replace', timeout=guard, env=env)
        return r.returncode, r.stdout + r.stderr, time.time() - t0
    except subprocess.TimeoutExpired as e:
        out = e.stdout.decode(errors='replace') if isinstance(e.stdout, bytes) else (e.stdout or '')
        return None, out + '\n(timeout after %.0f s)' % guard, time.time() - t0


def vtk_array(path, name):
    """DataArray `name` (Float64 or Float32) of a VTK XML file ('Points' for the point coordinates), flat tuple."""
    text = open(path).read()
    zlib_ = 'vtkZLibDataCompressor' in text
    i = text.index('<Points>') if name == 'Points' else text.index(f'Name="{name}"')
    i = text.index('<DataArray', i) if name == 'Points' else i
    tag = text[i:text.index('>', i)]
    fmt, item = ('f', 4) if 'Float32' in tag else ('d', 8)
    data = text[text.index('>', i) + 1:text.index('</DataArray>', i)].strip()
    if not zlib_:
        raw = base64.b64decode(data)
        n = struct.unpack('<I', raw[:4])[0]
        payload = raw[4:4 + n]
    else:
        first = base64.b64decode(data[:8])
        nblocks = struct.unpack('<I', first[:4])[0]
        hlen = 4 * (3 + nblocks)
        hchars = 4 * ((hlen + 2) // 3)
        header = struct.unpack(f'<{3 + nblocks}I', base64.b64decode(data[:hchars])[:hlen])
        comp = base64.b64decode(data[hchars:])
        payload, pos = b'', 0
        for size in header[3:]:
            payload += zlib.decompress(comp[pos:pos + size])
            pos += size
    return struct.unpack(f'<{len(payload) // item}{fmt}', payload)
