"""The states of a reported anomaly (docs/operations.md, "The life of an alert").

``provisional``: its verdict can still change (its program run is open, or has not settled: the
population it is judged against still grows). ``final``: it cannot (its run settled; a stream
detector's interval, which is judged once). ``cleared``: an earlier run reported it, and it is no
longer anomalous.
"""

PROVISIONAL = "provisional"
FINAL = "final"
CLEARED = "cleared"
STATES = (PROVISIONAL, FINAL, CLEARED)
