"""uvmms: user-facing tools on top of the UVMMS physics, control and co-simulation packages.

* ``uvmms.plots``    ``make_plots``: PNG figures of a scenario record (paper Figures 13-16)
* ``uvmms.summary``  ``summarize`` / ``format_summary``: run metrics and a terminal table
"""
