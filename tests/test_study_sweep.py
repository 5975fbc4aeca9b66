"""Sweeps: 8 crack lengths on a real Dask LocalCluster (scheduler and workers in
their own processes) give exactly the serial numbers, through one shared cache."""

import pytest

import oxgear as ox
import oxgear.study as st

LENGTHS = [1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3, 7e-3, 8e-3]
KEYS = [
    "stiffness.sun_planet.sun.max_loss",
    "stiffness.planet_ring.ring.max_loss",
    "phasing.sun.sun_planet.min_over_healthy_min",
]


def _base():
    return st.StudyConfig.default().with_values(
        {
            "spur_pair.enabled": False,
            "dynamics.enabled": False,
            "cracks.cases": ["healthy", "sun", "ring"],
            "stiffness.positions_per_cycle": 24,
        }
    )


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    return ox.sweep(_base(), "cracks.length", LENGTHS, cache=tmp_path_factory.mktemp("serial"))


def test_serial_sweep_grows_the_loss_with_the_crack(serial, tmp_path):
    loss = serial.column(KEYS[0])
    assert loss == sorted(loss) and loss[0] < 0.02 < loss[-1]
    # Only the first case computed the healthy curves; the others read them.
    healthy = [s["stiffness"]["cached"] for s in serial.status]
    assert healthy[0] == 0 and all(h == 2 for h in healthy[1:])
    path = serial.save(tmp_path)
    assert path.read_text().splitlines()[0].startswith("cracks.length,")


def test_dask_local_cluster_gives_the_serial_numbers(serial, tmp_path):
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        pids = set(client.run(lambda: __import__("os").getpid()).values())
        res = ox.sweep(
            _base(), "cracks.length", LENGTHS, executor=client.get_executor(), cache=tmp_path
        )
    assert res.numbers == serial.numbers  # exactly: same code, same inputs
    assert len(pids) == 2 and not pids & {__import__("os").getpid()}
    # Racing workers computed the shared healthy curves at most once each; the cache
    # holds one entry per curve.
    cache = st.Cache(tmp_path)
    entries = [p for p in (cache.root / "stiffness").glob("*/*") if not p.name.startswith(".")]
    assert len(entries) == 2 + 2 * len(LENGTHS)


def test_a_bad_value_stops_the_sweep_before_it_runs(tmp_path):
    with pytest.raises(st.StudyConfigError, match=r"cracks\.length = -0\.001: must be > 0"):
        ox.sweep(_base(), "cracks.length", [1e-3, -1e-3], cache=tmp_path)
    assert not any(tmp_path.iterdir())
