"""pytest setup: the thermodem package of the build tree (THERMODEM_BUILD: the build folder)."""
import os
import sys

BUILD = os.environ.get("THERMODEM_BUILD")
if BUILD:
    sys.path.insert(0, os.path.join(BUILD, "python"))
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
