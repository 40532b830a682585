"""Fixtures of the optimizer tests."""

import pytest

from eosma.ik import methods
from eosma.optim import registry
from tests.optim.plugin_support import RECORDERS


@pytest.fixture
def clean_registry(monkeypatch):
    """Each test starts from (and leaves) the registry as it was."""
    monkeypatch.setattr(registry, "_registered", dict(registry._registered))
    monkeypatch.setattr(registry, "_plugins", None if registry._plugins is None
                        else dict(registry._plugins))
    monkeypatch.setattr(registry, "_plugin_errors", dict(registry._plugin_errors))
    monkeypatch.setattr(methods, "_paper_methods", dict(methods._paper_methods))
    monkeypatch.setattr(methods, "_registered", dict(methods._registered))
    RECORDERS.clear()
