"""spacedyn: kinematics and dynamics of free-flying space robots (SpaceDyn's algorithms).

The names mirror the C++ library's (docs/python.md): ``sd.Model(sd.rrc7_parameters())``,
``sd.Data(model)``, ``sd.State(model)``, ``sd.inertia_matrix(model, data, state)``. Arrays are
float64 numpy arrays in the layouts of docs/python.md; every result is a new array.
"""

from ._spacedyn import *  # noqa: F401,F403
from ._spacedyn import __version__, InputError, ModelError, OutputError  # noqa: F401
