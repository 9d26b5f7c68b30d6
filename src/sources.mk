# What the program is built from, in one place: included by the Makefile
# and by tests/fuzz/Makefile.fuzz.  Names are relative to src/.

# Every folder a source may include from, as -I options.
QR_INCLUDES	 = -Iinclude -Isrc -Isrc/core -Isrc/kernel -Isrc/stream \
		   -Isrc/gltf -Isrc/gltf/load -Isrc/gltf/edit -Isrc/gltf/write \
		   -Isrc/preview -Isrc/mesh

# The C core: quaternion maths, rotation preparation, command-line
# numbers and rotations, statuses and limits, drawable geometry.
QR_CORE_C	 = core/status.c core/limits.c core/quat.c core/rotation.c \
		   core/parse.c core/rotspec.c core/geometry.c \
		   core/verify.c core/diag.c
# The kernels: dispatch and the scalar reference; the SIMD kernels exist
# for x86-64, each compiled with its own ISA flags (by file name) and
# chosen at run time.
QR_KERNEL_C	 = kernel/kernel.c kernel/kernel_scalar.c
QR_KERNEL_ISA_C	 = kernel/kernel_sse2.c kernel/kernel_avx2.c \
		   kernel/kernel_avx512.c
ISA_FLAGS_kernel_sse2	= -msse2
ISA_FLAGS_kernel_avx2	= -mavx2
ISA_FLAGS_kernel_avx512	= -mavx512f -mavx512vl -mavx512dq
# The streams: buffered input and atomic output, format detection, the
# OBJ and PLY edits (PLY's header, binary values, binary and ascii bodies
# and conversion mesh each in a file of its own), exact number moves;
# number text behind a C interface in C++.
QR_STREAM_C	 = stream/io.c stream/detect.c stream/format.c \
		   stream/textrot.c stream/obj.c stream/ply.c \
		   stream/ply_header.c stream/ply_values.c stream/ply_binary.c \
		   stream/ply_mesh.c stream/ply_ascii.c \
		   stream/verify_stream.c
QR_STREAM_CXX	 = stream/numtext.cpp
# The --preview renderer: views with a z-buffer, its bitmap font, PNG
# encoding (stb_image_write, header-only from Debian's libstb-dev).
QR_PREVIEW_C	 = preview/render.c preview/font.c preview/png.c
# Conversion: the mesh the readers build, the OFF and STL readers, the OBJ
# and GLB writers; the PLY, OFF and STL writers are OpenMesh's, behind a
# C interface in C++ (linked by the program and the unit tests only).
QR_MESH_C	 = mesh/mesh.c mesh/off.c mesh/stl.c mesh/mesh_obj.c \
		   mesh/mesh_glb.c
QR_MESH_CXX	 = mesh/mesh_openmesh.cpp mesh/mesh_draco.cpp
QR_MESH_LIBS	 = -lOpenMeshCore
# The command-line program: the only code that prints or exits.
QR_CLI_C	 = cli/main.c cli/options.c cli/messages.c cli/print.c \
		   cli/stream_driver.c cli/gltf_driver.c cli/resources.c \
		   cli/materials.c cli/batch.c cli/frames.c cli/preview.c \
		   cli/verify.c cli/convert.c
# The glTF adapter, C++ behind extern "C" (include/quatrot/gltf*.h):
# loading, editing and writing.  tinygltf's implementation is compiled
# from Debian's header into our own translation unit (gltf_tinygltf.cpp),
# its namespace renamed: libdraco exports a clashing copy of the plain
# tinygltf symbols.
QR_GLTF_CXX	 = gltf/load/gltf_container.cpp gltf/load/gltf_json.cpp \
		   gltf/load/gltf_uri.cpp gltf/load/gltf_validate_get.cpp \
		   gltf/load/gltf_validate_mesh.cpp \
		   gltf/load/gltf_validate_scene.cpp \
		   gltf/load/gltf_validate_data.cpp \
		   gltf/load/gltf_tinygltf.cpp gltf/load/gltf_load.cpp \
		   gltf/edit/gltf_edit.cpp gltf/edit/gltf_bake.cpp \
		   gltf/edit/gltf_root.cpp gltf/edit/gltf_local.cpp \
		   gltf/edit/gltf_draco.cpp gltf/edit/gltf_meshopt.cpp \
		   gltf/edit/gltf_geometry.cpp gltf/edit/gltf_rotate.cpp \
		   gltf/edit/gltf_spin.cpp gltf/edit/gltf_verify.cpp \
		   gltf/write/json_splice.cpp \
		   gltf/write/gltf_output.cpp mesh/draco_stream.cpp
# Libraries besides libc: Draco and meshoptimizer for the adapter.
QR_LIBS		 = -ldraco -lmeshoptimizer -lm -pthread

# The library, as the program, the unit tests and the fuzz harnesses
# link it: C, the ISA kernels where the Makefile adds them, and C++.
QR_CORE_ALL_C	 = $(QR_CORE_C) $(QR_KERNEL_C) $(QR_STREAM_C) $(QR_PREVIEW_C) \
		   $(QR_MESH_C)
QR_CORE_CXX	 = $(QR_STREAM_CXX)
