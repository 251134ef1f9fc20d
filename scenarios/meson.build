# scenarios/: scene files only; nothing to build.
scenarios_dir = meson.current_source_dir()
