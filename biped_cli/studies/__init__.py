"""Studies: compositions of many runs with the report — ``reproduce`` (the thesis's sweep
and the forgetting study, then the report) and the CI ``regression`` sweep held to a baseline.
May import everything below it (experiments, report and what they import); only ``cli``
imports it.
"""
