"""bdpd: drive-by bridge monitoring by Bridge Displacement Profile Difference.

After Elhattab, Uddin & OBrien (2016), "Drive-by bridge damage monitoring using Bridge
Displacement Profile Difference", J. Civil Struct. Health Monit. 6:839-850,
doi:10.1007/s13349-016-0203-6.

Modules: :mod:`bdpd.vehicle` (quarter car), :mod:`bdpd.beam` (beam FE bridge),
:mod:`bdpd.damage` (cracks and stiffness fields), :mod:`bdpd.modal` (eigen-analysis,
Rayleigh damping), :mod:`bdpd.road` (profiles), :mod:`bdpd.vbi` (vehicle-bridge
interaction), :mod:`bdpd.inversion` (apparent profile), :mod:`bdpd.difference`
(BDPD), :mod:`bdpd.dataset` / :mod:`bdpd.io` (xarray and netCDF),
:mod:`bdpd.simulation` (a measurement end to end), :mod:`bdpd.cli`.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("bdpd")
except PackageNotFoundError:  # pragma: no cover
    __version__ = "0+unknown"
