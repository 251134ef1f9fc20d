# Builds run_scene against an installed libstrapsim through pkg-config.
# For a prefix or DESTDIR install set PKG_CONFIG_PATH (and, for a DESTDIR,
# PKG_CONFIG_SYSROOT_DIR) to it, and LD_LIBRARY_PATH to run the program.
PKG_CONFIG ?= pkg-config
CFLAGS ?= -O2 -Wall -Wextra -std=c17
STRAPSIM_CFLAGS := $(shell $(PKG_CONFIG) --cflags strapsim)
STRAPSIM_LIBS := $(shell $(PKG_CONFIG) --libs strapsim)

run_scene: run_scene.c
	$(CC) $(CFLAGS) $(STRAPSIM_CFLAGS) -o $@ run_scene.c $(STRAPSIM_LIBS)

clean:
	rm -f run_scene

.PHONY: clean
