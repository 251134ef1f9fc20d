# python/: the strapsim module (ctypes over libstrapsim.so; the standard
# library alone, numpy/pandas used when importable), installed into the
# python3 that runs meson (Debian's: /usr/lib/python3/dist-packages).
python3.install_sources('strapsim/__init__.py', subdir : 'strapsim')
