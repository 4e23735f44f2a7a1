"""Scenario configuration (one YAML file per scenario in ``config/``): the schema
(:mod:`.schema`), its generic validator (:mod:`.validation`) and the file loading
(:mod:`.loader`). Import the public names from here.

The package exports what :mod:`.schema` and :mod:`.loader` export (their own ``__all__``, kept
beside the definitions) and :class:`~.validation.ConfigError`: a name added to either module's
``__all__`` is exported here without a second list to keep.
"""

from . import loader, schema
from .loader import *  # noqa: F403  (its __all__)
from .schema import *  # noqa: F403  (its __all__)
from .validation import ConfigError

__all__ = ["ConfigError", *schema.__all__, *loader.__all__]
