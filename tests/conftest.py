import matplotlib

matplotlib.use("Agg")


# Study runner (issue 11): tests never touch the user's stage cache.
import pytest


@pytest.fixture(autouse=True, scope="session")
def _private_study_cache(tmp_path_factory):
    import os

    os.environ["OXGEAR_CACHE"] = str(tmp_path_factory.mktemp("oxgear-cache"))
