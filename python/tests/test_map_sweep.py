"""Detection maps: the same numbers (and file bytes) as `vibrissa map`, whole, by shard and on a Dask
LocalCluster."""

import subprocess

import numpy as np
import pytest

import vibrissa

SMALL = dict(contact=(0.3, 0.7, 3), phase=(-0.6, 0.6, 4), modes=8, rate=25e3)


def test_shards_tile_the_whole_map():
    whole = vibrissa.detection_map("rat-c1", **SMALL)
    parts = [vibrissa.detection_map("rat-c1", shard=(i, 5), **SMALL) for i in range(1, 6)]
    for name in ("contact", "phase", "tau_total_s", "tau_filtered_s"):
        np.testing.assert_array_equal(np.concatenate([getattr(p, name) for p in parts]),
                                      getattr(whole, name))
    c, p, v = whole.grid()
    assert v.shape == (3, 4) and c[0] == 0.3 and p[-1] == 0.6
    # The paper's ordering (Fig. 10): the filtered detector is never slower where both detect.
    both = ~np.isnan(whole.tau_total_s) & ~np.isnan(whole.tau_filtered_s)
    assert np.all(whole.tau_filtered_s[both] <= whole.tau_total_s[both] + 1e-12)


def test_to_csv_writes_the_bytes_of_vibrissa_map(tmp_path, cli):
    m = vibrissa.detection_map("rat-c1", noise=2e-9, seed=3, **SMALL)
    ours = tmp_path / "py.csv"
    m.to_csv(ours)
    theirs = tmp_path / "cli.csv"
    subprocess.run([cli, "map", "--whisker", "rat-c1", "--contact", "0.3:0.7:3",
                    "--phase", "-0.6:0.6:4", "--modes", "8", "--rate", "25000",
                    "--noise", "2e-9", "--seed", "3", "--out", str(theirs)],
                   check=True, capture_output=True)
    assert ours.read_bytes() == theirs.read_bytes()


def test_bad_map_arguments():
    with pytest.raises(ValueError, match="contact"):
        vibrissa.detection_map("rat-c1", contact=(0.3, 1.2, 3), phase=(0, 0.5, 2), modes=4)
    with pytest.raises(ValueError, match="phase"):
        vibrissa.detection_map("rat-c1", contact=(0.3, 0.5, 2), phase=(0, 1.0, 2), modes=4)
    with pytest.raises(ValueError, match="shard"):
        vibrissa.detection_map("rat-c1", shard=(3, 2), **SMALL)
    with pytest.raises(ValueError, match="engine"):
        vibrissa.detection_map("rat-c1", engine="exact", **SMALL)
    with pytest.raises(ValueError, match="count"):
        vibrissa.detection_map("rat-c1", contact=(0.3, 0.5, 0), phase=(0, 0.5, 2))


def test_a_dask_sweep_is_the_single_process_map():
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        swept = vibrissa.sweep("rat-c1", client=client, shards=5, noise=2e-9, seed=3, **SMALL)
        whiskers = [vibrissa.Whisker.preset("rat-c1"), vibrissa.Whisker.preset("rat-c1").with_zeta(0.1)]
        many = vibrissa.sweep(whiskers, client=client, shards=3, **SMALL)
    one = vibrissa.detection_map("rat-c1", noise=2e-9, seed=3, **SMALL)
    for name in ("contact", "phase", "tau_total_s", "tau_filtered_s"):
        np.testing.assert_array_equal(getattr(swept, name), getattr(one, name))
    assert swept.sigma_w == one.sigma_w
    assert len(many) == 2
    damped = vibrissa.detection_map(whiskers[1], **SMALL)
    np.testing.assert_array_equal(many[1].tau_filtered_s, damped.tau_filtered_s)


def test_sweep_and_detection_map_share_their_defaults():
    import inspect

    from vibrissa import detection

    params = inspect.signature(vibrissa.detection_map).parameters
    for name, default in detection._MAP_DEFAULTS.items():
        assert params[name].default == default, name
