# tests for coordination
