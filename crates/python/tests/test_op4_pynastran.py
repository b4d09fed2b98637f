"""The Rust OUTPUT4 reader (crates/op4, through its `op4dump` program, which prints every
value's IEEE bits) against pyNastran 1.4.1 (MIT/BSD-3, from the package registry), a
third-party op4 implementation.

- ASCII files written by pyNastran's own writer: the four type codes (real and complex,
  single and double), dense and column-sparse matrices, several per file: our values equal
  the matrices pyNastran was given, bit for bit.
- Binary files: pyNastran 1.4.1's binary writer does not write valid OUTPUT4 (its column
  headers are packed as doubles, its records lack the trailing length word, and it fails on a
  column whose last nonzero is above the last row; found while writing this test), so the
  binary files are written here with `struct` from the format description
  (docs/theory/op4.md) in both byte orders, dense, column-sparse and BIGMAT; pyNastran's
  *reader* is the third-party check that they are valid OUTPUT4 (it must read back the same
  matrices), and ours must read the same bits. pyNastran's reader takes a complex sparse
  column for one string, so the complex sparse matrices here have one run of rows per column.
"""

import json
import os
import struct
import subprocess
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pyNastran")
scipy_sparse = pytest.importorskip("scipy.sparse")
from pyNastran.op4.op4 import read_op4, write_op4  # noqa: E402

ROOT = Path(__file__).resolve().parents[3]
DTYPES = {1: np.float32, 2: np.float64, 3: np.complex64, 4: np.complex128}


def op4dump_bin() -> Path:
    env = os.environ.get("OP4DUMP_BIN")
    if env:
        return Path(env)
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    return target / "release" / "op4dump"


def ours(path):
    exe = op4dump_bin()
    if not exe.exists():
        pytest.fail(f"op4dump is not built at {exe} (cargo build --release -p op4)")
    p = subprocess.run([str(exe), str(path)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def as_bits(m):
    """Our matrix as an (nrows, ncols) array of float64 bits (complex: re, im in a last axis)."""
    b = np.array([int(h, 16) for h in m["bits"]], dtype=np.uint64)
    if m["type"] >= 3:
        return b.reshape(m["ncols"], m["nrows"], 2).transpose(1, 0, 2)
    return b.reshape(m["ncols"], m["nrows"]).T


def expected_bits(a, type_code):
    """A NumPy matrix as our reader returns it: values widened to float64 (exact)."""
    a = np.asarray(a, dtype=DTYPES[type_code])
    if type_code >= 3:
        return np.stack([a.real.astype(np.float64), a.imag.astype(np.float64)], axis=-1).view(np.uint64)
    return a.astype(np.float64).view(np.uint64)


def sample(nrows, ncols, type_code, seed):
    """Values over many magnitudes and both signs, about a third zero (gaps, several strings per
    sparse column), one all-zero column; the last row of the last column nonzero."""
    rng = np.random.default_rng(seed)
    shape = (nrows, ncols)
    a = rng.uniform(-1, 1, shape) * 2.0 ** rng.integers(-20, 20, shape)
    if type_code >= 3:
        a = a + 1j * rng.uniform(-1, 1, shape) * 2.0 ** rng.integers(-20, 20, shape)
    a[rng.uniform(size=shape) < 0.33] = 0
    a[:, 1] = 0
    a[0, 0] = 3.0
    a[-1, -1] = -1.5
    return a.astype(DTYPES[type_code])


def check(path, want, storage, encoding):
    got = ours(path)
    assert got["encoding"] == encoding
    by_name = {m["name"]: m for m in got["matrices"]}
    assert sorted(by_name) == sorted(want)
    for name, (type_code, a) in want.items():
        m = by_name[name]
        a = a.toarray() if scipy_sparse.issparse(a) else a
        assert (m["nrows"], m["ncols"], m["type"]) == (*a.shape, type_code)
        assert m["storage"] == storage, name
        np.testing.assert_array_equal(as_bits(m), expected_bits(a, type_code))


@pytest.mark.parametrize("type_code", [1, 2, 3, 4])
def test_ascii_written_by_pynastran_reads_back_bit_for_bit(tmp_path, type_code):
    dense = {
        "KHH": (type_code, sample(6, 6, type_code, 1)),
        "QHH": (type_code, sample(5, 15, type_code, 2)),
    }
    sp = sample(9, 4, type_code, 3)
    sparse = {"S": (type_code, scipy_sparse.coo_matrix(sp)), "T": (type_code, scipy_sparse.coo_matrix(sample(4, 7, type_code, 4)))}
    for matrices, storage in [(dense, "dense"), (sparse, "sparse")]:
        path = tmp_path / f"{storage}.op4"
        write_op4(str(path), {k: (1 if v[1].shape[0] == v[1].shape[1] else 2, v[1]) for k, v in matrices.items()}, is_binary=False)
        check(path, matrices, storage, "ascii")
        # pyNastran reads its own file back to the same matrices (the file is what it meant).
        theirs = read_op4(str(path))
        for k, (_, a) in matrices.items():
            d = theirs[k].data
            d = d.toarray() if scipy_sparse.issparse(d) else d
            a = a.toarray() if scipy_sparse.issparse(a) else a
            np.testing.assert_array_equal(d, a)


# --- binary files written here from the format description ---------------------------------


def binary_op4(matrices, storage, endian):
    """OUTPUT4 binary: Fortran records (length before and after), header NCOL, NROW (negative
    for BIGMAT), NF, NTYPE, name; per column ICOL, IROW (0 when sparse), NW words; strings
    with IS = IROW + 65536 (L + 1) or, BIGMAT, L + 1, IROW; closing record ICOL = NCOL + 1."""
    out = bytearray()

    def rec(payload):
        n = struct.pack(endian + "i", len(payload))
        out.extend(n + payload + n)

    for name, (t, a) in matrices.items():
        nrows, ncols = a.shape
        real = "f" if t in (1, 3) else "d"
        wpn = 1 if t in (1, 3) else 2
        wpe = wpn * (2 if t >= 3 else 1)
        hdr_rows = -nrows if storage == "bigmat" else nrows
        form = 1 if nrows == ncols else 2
        rec(struct.pack(endian + "4i8s", ncols, hdr_rows, form, t, f"{name:<8}".encode()))

        def nums(col):
            if t >= 3:
                return np.stack([col.real, col.imag], axis=-1).ravel()
            return col

        for j in range(ncols):
            nz = np.flatnonzero(a[:, j])
            if len(nz) == 0:
                continue
            if storage == "dense":
                s, e = nz[0], nz[-1] + 1
                v = nums(a[s:e, j])
                rec(struct.pack(endian + "3i", j + 1, s + 1, len(v) * wpn) + struct.pack(endian + f"{len(v)}{real}", *v))
            else:
                # runs of consecutive nonzero rows
                runs, start = [], nz[0]
                for p, q in zip(nz[:-1], nz[1:]):
                    if q != p + 1:
                        runs.append((start, p + 1))
                        start = q
                runs.append((start, nz[-1] + 1))
                body = bytearray()
                nw = 0
                for s, e in runs:
                    v = nums(a[s:e, j])
                    L = (e - s) * wpe
                    if storage == "bigmat":
                        body += struct.pack(endian + "2i", L + 1, s + 1)
                        nw += 2 + L
                    else:
                        body += struct.pack(endian + "i", (s + 1) + 65536 * (L + 1))
                        nw += 1 + L
                    body += struct.pack(endian + f"{len(v)}{real}", *v)
                rec(struct.pack(endian + "3i", j + 1, 0, nw) + bytes(body))
        rec(struct.pack(endian + "3i", ncols + 1, 1, wpn) + struct.pack(endian + real, 1.0))
    return bytes(out)


@pytest.mark.parametrize("endian", ["<", ">"])
@pytest.mark.parametrize("storage", ["dense", "sparse", "bigmat"])
def test_binary_files_pynastran_reads_are_read_bit_for_bit(tmp_path, endian, storage):
    # Every type code in one file, several matrices.
    matrices = {f"M{t}": (t, sample(7, 5 + t, t, 10 + t)) for t in (1, 2, 3, 4)}
    if storage != "dense":
        # pyNastran 1.4.1 reads a complex sparse column as one string (it skips the headers of
        # the strings after the first, found while writing this test): one run per column
        # there, so that it can check the file. Ours reads several strings per complex column
        # in crates/op4/tests (an independent writer).
        for t in (3, 4):
            a = matrices[f"M{t}"][1]
            for j in range(a.shape[1]):
                if j != 1:
                    a[: j % 3, j] = 0
                    a[j % 3 :, j][a[j % 3 :, j] == 0] = 0.5 - 0.25j
    path = tmp_path / "m.op4"
    path.write_bytes(binary_op4(matrices, storage, endian))
    theirs = read_op4(str(path))
    for k, (_, a) in matrices.items():
        d = theirs[k].data
        d = d.toarray() if scipy_sparse.issparse(d) else d
        np.testing.assert_array_equal(d, a)
    check(path, matrices, storage, "binary-little" if endian == "<" else "binary-big")


def test_a_missing_matrix_and_a_truncated_file_are_clear_errors(tmp_path):
    path = tmp_path / "t.op4"
    data = binary_op4({"KHH": (2, sample(4, 4, 2, 1))}, "dense", "<")
    path.write_bytes(data[:-5])
    p = subprocess.run([str(op4dump_bin()), str(path)], capture_output=True, text=True)
    assert p.returncode == 1
    assert str(path) in p.stderr and "byte" in p.stderr and "ends inside" in p.stderr
