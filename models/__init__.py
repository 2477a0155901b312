"""Robot models of smclab, addressed as ``package://smclab/<file>``.

The URDFs are written from public facts (the papers' tables, Aldebaran's NAO V5 documentation
and the ROS description that follows it, Winter's anthropometric table); each URDF's header
names its sources. Use :func:`configure_parser` to register the package with a Drake
``Parser`` and :func:`model_url` to name a file in it.
"""

from pathlib import Path

__all__ = ["MODELS_DIR", "configure_parser", "model_path", "model_url"]

#: Folder holding the URDFs and ``package.xml``.
MODELS_DIR = Path(__file__).resolve().parent


def configure_parser(parser):
    """Register ``package://smclab`` with a Drake ``Parser``'s package map.

    Parameters
    ----------
    parser : pydrake.multibody.parsing.Parser
        The parser to configure; it is returned for chaining.
    """
    package_map = parser.package_map()
    if not package_map.Contains("smclab"):
        package_map.AddPackageXml(str(MODELS_DIR / "package.xml"))
    return parser


def model_path(name):
    """Return the absolute path of model file ``name`` (for example ``"arm3.urdf"``).

    Raises
    ------
    ValueError
        If there is no such model file.
    """
    path = MODELS_DIR / name
    if not path.is_file():
        available = sorted(p.name for p in MODELS_DIR.glob("*.urdf"))
        raise ValueError(f"unknown model {name!r}; available: {', '.join(available)}")
    return path


def model_url(name):
    """Return ``package://smclab/<name>`` after checking the file exists."""
    model_path(name)
    return f"package://smclab/{name}"
