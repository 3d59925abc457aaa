# tests for plant/
