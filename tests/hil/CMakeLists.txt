# tests for hil/
