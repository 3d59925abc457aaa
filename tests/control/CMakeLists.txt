# tests for control/
