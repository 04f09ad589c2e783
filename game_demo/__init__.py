"""The demo game: window, camera, controls and the ImGui panel."""
