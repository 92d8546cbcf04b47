"""The stability monitor's logic (numpy only): joint states in, per-finger criterion and levels out."""
