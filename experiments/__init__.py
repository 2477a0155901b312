"""The papers' setups: their metrics, figures and report sections, the law x robot matrix,
the tuning command and the ``smclab`` command line."""
