"""Set plays planned against an opponent model and executed as MASTNs (study S4)."""
