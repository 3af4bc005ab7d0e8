# tests for scenes (filled in by the scenes work)
