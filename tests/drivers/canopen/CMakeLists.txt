# tests for drivers/canopen
