# tests for drivers/cia402
