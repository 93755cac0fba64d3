"""Recorded F/T import: known-answer recordings synthesised here, and the error messages."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy.spatial.transform import Rotation

from taskgrasp import cli
from taskgrasp.data.schemas import TWC
from taskgrasp.data.store import DatasetStore
from taskgrasp.tasks.ft_import import (
    FtCsvOptions,
    FtImportError,
    check_rigid_transform,
    import_ft_csv,
    sensor_to_tool,
)
from taskgrasp.tasks.ft_synth import FT_COLUMNS, synthesise_screwdriver_ft, to_sensor
from taskgrasp.tasks.twc import twc_arrays

G = np.array([0.0, 0.0, -9.81])
MASS = 0.35
W_CONTACT = np.array([1.5, -2.0, 4.0, 0.12, -0.05, 0.3])  # N, N m at the COM, tool frame


def _T(rotvec, p):
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec(rotvec).as_matrix()
    T[:3, 3] = p
    return T


T_TS = _T([0.3, -1.1, 0.7], [0.02, -0.015, 0.06])  # sensor pose in the tool frame


def _hand_recording(path, n=200, seed=0, constant_R=None):
    """A sensor between hand and tool reading -(W_CONTACT + weight) in mN / N mm, tool turning."""
    rng = np.random.default_rng(seed)
    R = (
        Rotation.from_matrix(np.repeat(constant_R[None], n, 0))
        if constant_R is not None
        else Rotation.from_rotvec(rng.normal(0, 1.0, (n, 3)))
    )
    weight = np.hstack([MASS * R.inv().apply(G), np.zeros((n, 3))])
    reading = to_sensor(-(W_CONTACT + weight), T_TS) * 1e3
    t = np.cumsum(rng.uniform(0.5, 1.5, n)) * 4.0  # irregular ms time stamps
    frame = pd.DataFrame(reading, columns=FT_COLUMNS)
    frame.insert(0, "t_ms", t)
    frame[["qx", "qy", "qz", "qw"]] = R.as_quat()
    frame.to_csv(path, index=False, float_format="%.17g")
    return weight


def _options(**kw):
    base = dict(time_column="t_ms", time_scale_s=1e-3, wrench_columns=FT_COLUMNS,
                force_scale_n=1e-3, torque_scale_nm=1e-3, T_tool_sensor=T_TS.tolist(),
                measures="hand", mass_kg=MASS, orientation_columns=("qx", "qy", "qz", "qw"),
                rate_hz=None, task="screwdriver_screwing", tool="screwdriver")  # fmt: skip
    return FtCsvOptions(**{**base, **kw})


def test_sensor_to_tool_matches_a_point_force_moved_between_frames():
    # independent first principles: a force f at point x_S (sensor coords) reads [f, x_S x f];
    # in the tool frame it is R f at x_T = R x_S + p, torque x_T x (R f) about the COM
    rng = np.random.default_rng(1)
    f, x_s = rng.normal(size=(50, 3)), rng.normal(size=(50, 3))
    w_s = np.hstack([f, np.cross(x_s, f)])
    R, p = T_TS[:3, :3], T_TS[:3, 3]
    f_t, x_t = f @ R.T, x_s @ R.T + p
    np.testing.assert_allclose(
        sensor_to_tool(w_s, T_TS), np.hstack([f_t, np.cross(x_t, f_t)]), atol=1e-12
    )
    np.testing.assert_allclose(to_sensor(sensor_to_tool(w_s, T_TS), T_TS), w_s, atol=1e-12)


def test_known_wrench_recovered_with_gravity_compensation(tmp_path):
    weight = _hand_recording(tmp_path / "rec.csv")
    res = import_ft_csv(tmp_path / "rec.csv", _options())
    assert res.table.schema.equals(TWC) and res.gravity_compensated and res.trials == 1
    n = res.table.num_rows
    np.testing.assert_allclose(twc_arrays(res.table, column="contact_wrench"),
                               np.tile(W_CONTACT, (n, 1)), atol=1e-9, rtol=0)  # fmt: skip
    np.testing.assert_allclose(twc_arrays(res.table, column="noncontact_wrench"), weight,
                               atol=1e-9, rtol=0)  # fmt: skip
    np.testing.assert_allclose(twc_arrays(res.table), W_CONTACT + weight, atol=1e-9, rtol=0)
    # the weight turns with the tool but keeps its magnitude m g
    np.testing.assert_allclose(np.linalg.norm(weight[:, :3], axis=1), MASS * 9.81)
    t = res.table["time_s"].to_numpy()
    assert t[0] == 0 and np.all(np.diff(t) > 0)
    assert set(res.table["n_contacts"].to_pylist()) == {-1}
    assert res.table["task"].to_pylist()[0] == "screwdriver_screwing"


def test_constant_orientation_and_resampling(tmp_path):
    R = Rotation.from_rotvec([0.4, 0.2, -0.9]).as_matrix()
    weight = _hand_recording(tmp_path / "rec.csv", constant_R=R)
    res = import_ft_csv(
        tmp_path / "rec.csv",
        _options(orientation_columns=None, orientation=R.tolist(), rate_hz=100.0),
    )
    t = res.table["time_s"].to_numpy()
    np.testing.assert_allclose(np.diff(t), 0.01, atol=1e-12)  # uniform 100 Hz grid
    # a constant wrench stays exactly constant under linear interpolation
    w = twc_arrays(res.table)
    np.testing.assert_allclose(w, np.tile(W_CONTACT + weight[0], (len(w), 1)), atol=1e-9)


def test_resampling_interpolates_linearly(tmp_path):
    t = np.array([0.0, 0.013, 0.021, 0.05, 0.061, 0.1])
    w = np.outer(t, [1, 2, 3, 4, 5, 6]) + np.arange(6)  # linear in time
    frame = pd.DataFrame(w, columns=["fx", "fy", "fz", "tx", "ty", "tz"])
    frame.insert(0, "time", t)
    frame.to_csv(tmp_path / "lin.csv", index=False, float_format="%.17g")
    res = import_ft_csv(tmp_path / "lin.csv", FtCsvOptions(measures="contact", rate_hz=100.0))
    grid = np.arange(11) * 0.01
    np.testing.assert_allclose(res.table["time_s"].to_numpy(), grid, atol=1e-12)
    expected = np.outer(grid, [1, 2, 3, 4, 5, 6]) + np.arange(6)
    np.testing.assert_allclose(twc_arrays(res.table, column="contact_wrench"), expected,
                               atol=1e-12)  # fmt: skip
    assert not res.gravity_compensated
    assert np.all(twc_arrays(res.table, column="noncontact_wrench") == 0)


def test_contact_sensor_adds_the_weight(tmp_path):
    R = Rotation.from_rotvec([0.0, 0.5, 0.0]).as_matrix()
    weight = np.hstack([MASS * R.T @ G, np.zeros(3)])
    reading = np.tile(to_sensor(W_CONTACT[None], T_TS)[0], (5, 1))
    frame = pd.DataFrame(reading, columns=["fx", "fy", "fz", "tx", "ty", "tz"])
    frame.insert(0, "time", np.arange(5) * 0.01)
    frame.to_csv(tmp_path / "c.csv", index=False, float_format="%.17g")
    q = Rotation.from_matrix(R).as_quat().tolist()
    opts = FtCsvOptions(T_tool_sensor=T_TS.tolist(), measures="contact", mass_kg=MASS,
                        orientation=q, rate_hz=None)  # fmt: skip
    res = import_ft_csv(tmp_path / "c.csv", opts)
    np.testing.assert_allclose(twc_arrays(res.table, column="contact_wrench"),
                               np.tile(W_CONTACT, (5, 1)), atol=1e-12)  # fmt: skip
    np.testing.assert_allclose(twc_arrays(res.table), np.tile(W_CONTACT + weight, (5, 1)),
                               atol=1e-12)  # fmt: skip


def test_synthesised_screwdriver_recording_round_trips(tmp_path):
    frame, truth = synthesise_screwdriver_ft(np.random.default_rng(3), trials=2, noise=False)
    frame.to_csv(tmp_path / "s.csv", index=False, float_format="%.17g")
    res = import_ft_csv(tmp_path / "s.csv", _options(time_column="time_ms", trial_column="trial",
                                                     T_tool_sensor=truth["T_tool_sensor"].tolist(),
                                                     mass_kg=truth["mass_kg"]))  # fmt: skip
    assert res.trials == 2 and sorted(set(res.table["trial"].to_pylist())) == [0, 1]
    np.testing.assert_allclose(twc_arrays(res.table, column="contact_wrench"), truth["contact"],
                               atol=1e-9)  # fmt: skip
    # the screwdriver's signature: axial push and torque about the shaft dominate the contact
    c = twc_arrays(res.table, column="contact_wrench")
    assert np.abs(c[:, 0]).max() > 5 * np.abs(c[:, 1:3]).max()
    assert np.abs(c[:, 3]).max() > 0.5


# -- errors -------------------------------------------------------------------------------


def test_missing_columns_are_named_with_the_found_ones(tmp_path):
    _hand_recording(tmp_path / "rec.csv", n=5)
    with pytest.raises(FtImportError, match=r"no column\(s\) \['Fx'\]; found columns \['t_ms'"):
        import_ft_csv(tmp_path / "rec.csv", _options(wrench_columns=("Fx", *FT_COLUMNS[1:])))


def test_nan_rows_are_named_or_dropped(tmp_path):
    _hand_recording(tmp_path / "rec.csv", n=20)
    lines = (tmp_path / "rec.csv").read_text().splitlines()
    for i in (4, 9):  # file lines 5 and 10
        cells = lines[i].split(",")
        cells[2] = "nan" if i == 4 else ""
        lines[i] = ",".join(cells)
    (tmp_path / "rec.csv").write_text("\n".join(lines) + "\n")
    with pytest.raises(FtImportError, match=r"2 row\(s\) .* at CSV line\(s\) 5, 10;.*drop_nan"):
        import_ft_csv(tmp_path / "rec.csv", _options())
    res = import_ft_csv(tmp_path / "rec.csv", _options(drop_nan=True))
    assert res.dropped_lines == [5, 10] and res.table.num_rows == 18
    np.testing.assert_allclose(twc_arrays(res.table, column="contact_wrench")[0], W_CONTACT,
                               atol=1e-9)  # fmt: skip


def test_non_monotonic_time_names_the_line(tmp_path):
    _hand_recording(tmp_path / "rec.csv", n=10)
    frame = pd.read_csv(tmp_path / "rec.csv")
    frame.loc[6, "t_ms"] = frame.loc[5, "t_ms"]  # a duplicate stamp at file line 8
    frame.to_csv(tmp_path / "rec.csv", index=False, float_format="%.17g")
    with pytest.raises(FtImportError, match=r"not strictly increasing .* at CSV line 8"):
        import_ft_csv(tmp_path / "rec.csv", _options())


@pytest.mark.parametrize(
    ("T", "match"),
    [
        (np.diag([2.0, 1, 1, 1]), "not orthonormal"),
        (np.diag([-1.0, 1, 1, 1]), "reflection"),
        (np.vstack([np.eye(4)[:3], [0, 0, 1, 1]]), "last row"),
        (np.eye(3), "shape"),
        (np.full((4, 4), np.nan), "non-finite"),
    ],
)
def test_bad_transform_is_refused(T, match):
    with pytest.raises(FtImportError, match=match):
        check_rigid_transform(T)
    with pytest.raises(FtImportError, match=match):
        FtCsvOptions(T_tool_sensor=T.tolist())


def test_gravity_compensation_needs_an_orientation():
    with pytest.raises(FtImportError, match="needs the tool orientation"):
        FtCsvOptions(mass_kg=0.1)
    with pytest.raises(FtImportError, match="unit norm"):
        FtCsvOptions(mass_kg=0.1, orientation=(0, 0, 0, 2.0))


def test_cli_import_ft_writes_a_twc_version(tmp_path, capsys):
    frame, truth = synthesise_screwdriver_ft(np.random.default_rng(0), trials=1, noise=False)
    frame.to_csv(tmp_path / "s.csv", index=False, float_format="%.17g")
    T = ",".join(repr(float(x)) for x in truth["T_tool_sensor"].ravel())
    store = DatasetStore(tmp_path / "store")
    args = ["--root", str(store.root), "datasets", "import-ft", str(tmp_path / "s.csv"),
            "--name", "ft_rec", "--task", "screwdriver_screwing", "--tool", "screwdriver",
            "--time-column", "time_ms", "--time-scale-s", "0.001",
            "--wrench-columns", ",".join(FT_COLUMNS), "--force-scale-n", "0.001",
            "--torque-scale-nm", "0.001", "--mass-kg", "0.097",
            "--orientation-columns", "qx,qy,qz,qw", "--transform", T]  # fmt: skip
    assert cli.main([*args, "--time-column", "stamp"]) == cli.EXIT_USAGE
    err = capsys.readouterr().err
    assert "no column(s) ['stamp']" in err and len(err.strip().splitlines()) == 1
    assert cli.main(args) == 0
    assert "as ft_rec@1.0.0" in capsys.readouterr().out
    manifest = store.verify("ft_rec@1.0.0")
    assert manifest.kind == "twc" and manifest.provenance.source == "recorded"
    assert manifest.provenance.generator == "import-ft"
    table = store.load("ft_rec")
    assert table.schema.equals(TWC)
    assert cli.main(args) == cli.EXIT_USAGE  # immutable version
    assert "already exists" in capsys.readouterr().err
