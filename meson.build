project('sphflume', 'c', 'fortran',
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>=1.4.0',
  default_options : ['buildtype=release', 'b_ndebug=if-release', 'warning_level=1'])

py = import('python').find_installation(pure : false)
fs = import('fs')
numpy_dep = dependency('numpy')
openmp_dep = dependency('openmp')

# Native code for the machine that builds it (every install here compiles locally).
# The math flags let gfortran vectorise the pair loops (sqrt without errno, FP sums
# reassociated into SIMD lanes) while keeping NaN/Inf semantics for the guards
# (no -ffinite-math-only). Without them no pair loop vectorises (-fopt-info-vec).
fortran_args = ['-ffree-line-length-none', '-funroll-loops', '-fno-math-errno', '-fno-trapping-math',
                '-fassociative-math', '-fno-signed-zeros']
if get_option('native')
  fortran_args += ['-march=native']
endif
add_project_arguments(fortran_args, language : 'fortran')

# The calling convention (slots, columns, codes) comes from one table,
# python/sphflume/layout.py, written out as the Fortran module `layout`.
layout_src = custom_target('layout',
  input : ['fortran/generate_layout.py', 'python/sphflume/layout.py'],
  output : 'layout.f90',
  command : [py, '@INPUT0@', '@INPUT1@', '@OUTPUT@'])

# The specialised pair loops are stamped from templates at build time; listing
# the templates as dependencies makes an edit to any of them rebuild the loops
# (meson does not follow the preprocessor's #include).
interactions_src = custom_target('interactions',
  input : 'fortran/generate_interactions.py',
  output : 'interactions.F90',
  command : [py, '@INPUT@', '@OUTPUT@'],
  depend_files : files('fortran/interact_main.inc', 'fortran/interact_gather.inc', 'fortran/pair_sym.inc',
                       'fortran/boundary_pairs.inc', 'fortran/pair_rates.inc', 'fortran/kernel_shapes.inc',
                       'fortran/pair_terms.inc', 'fortran/rates_dummies.inc',
                       'fortran/shepard.inc', 'fortran/mls.inc', 'fortran/kgc.inc', 'fortran/boundary_continuity.inc',
                       'fortran/body_force.inc'))

core_sources = files(
  'fortran/kinds.f90',
  'fortran/kernels.F90',
  'fortran/eos.f90',
  'fortran/params.f90',
  'fortran/cells.f90',
  'fortran/views.f90',
  'fortran/walls.f90',
  'fortran/paddle.f90',
  'fortran/bodies.f90',
  'fortran/records.f90',
  'fortran/stepper.f90',
)
core_lib = static_library('sphcore', layout_src, core_sources, interactions_src,
  include_directories : include_directories('fortran'),
  dependencies : openmp_dep,
  pic : true)

# f2py: the C wrapper is generated from the API file at build time.
f2py_src = run_command(py, ['-c',
  'import numpy.f2py, os; print(os.path.join(os.path.dirname(numpy.f2py.__file__), "src"))'],
  check : true).stdout().strip()
# Meson refuses absolute include paths inside the source tree (a virtualenv in the
# checkout puts numpy there), so the f2py include dir is given relative to it.
f2py_inc = include_directories(fs.relative_to(f2py_src, meson.current_source_dir()))

f2py_wrapper = custom_target('_core_f2py',
  input : ['fortran/api.f90', 'fortran/.f2py_f2cmap'],
  output : ['_coremodule.c', '_core-f2pywrappers.f'],
  command : [py, '-m', 'numpy.f2py', '@INPUT0@', '-m', '_core', '--lower',
             '--f2cmap', '@INPUT1@', '--build-dir', '@OUTDIR@'])

py.extension_module('_core',
  ['fortran/api.f90', f2py_wrapper, fs.relative_to(f2py_src / 'fortranobject.c', meson.current_source_dir())],
  include_directories : f2py_inc,
  link_with : core_lib,
  dependencies : [numpy_dep, openmp_dep],
  install : true,
  subdir : 'sphflume')

# The standalone solver for long runs (no Python at run time). It needs HDF5's
# Fortran library (Debian: libhdf5-dev, which ./quickstart.sh installs); without
# it the Python package still builds and 'sphflume solve' explains what is missing.
hdf5_dep = dependency('hdf5', language : 'fortran', required : false)
if hdf5_dep.found()
  executable('sphflume-solve', ['fortran/process.f90', 'fortran/h5io.f90', 'fortran/standalone.f90'],
    link_with : core_lib,
    dependencies : [hdf5_dep, openmp_dep],
    install : true,
    install_dir : py.get_install_dir() / 'sphflume')
else
  message('HDF5 Fortran library not found: sphflume-solve is not built')
endif

py.install_sources(
  files(
    'python/sphflume/__init__.py',
    'python/sphflume/__main__.py',
    'python/sphflume/layout.py',
    'python/sphflume/errors.py',
    'python/sphflume/case.py',
    'python/sphflume/scene.py',
    'python/sphflume/core.py',
    'python/sphflume/output.py',
    'python/sphflume/run.py',
    'python/sphflume/stop_signals.py',
    'python/sphflume/diagnostics.py',
    'python/sphflume/plots.py',
    'python/sphflume/waves.py',
    'python/sphflume/gauges.py',
    'python/sphflume/wave_analysis.py',
    'python/sphflume/cli.py',
    'python/sphflume/body_analysis.py',
    'python/sphflume/runfile.py',
    'python/sphflume/sweep.py',
    'python/sphflume/standalone.py',
    'python/sphflume/stress.py',
    'python/sphflume/geometry.py',
    'python/sphflume/irregular.py',
    'python/sphflume/kernels.py',
  ),
  subdir : 'sphflume')
