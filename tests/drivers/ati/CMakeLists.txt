# tests for drivers/ati
