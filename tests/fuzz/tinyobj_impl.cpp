// tinyobjloader's implementation, instrumented with the fuzz targets (the library Debian
// ships is built from this same header; the normal build links that library instead).
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
