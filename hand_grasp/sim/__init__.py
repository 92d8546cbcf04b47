"""The hand (numpy only): three fingers on a palm, workpieces, contacts, quasi-static stepping."""
