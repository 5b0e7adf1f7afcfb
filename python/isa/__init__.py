"""The ISA test suite, independent reference models and an fmpy driver for the StictionValve FMU."""
