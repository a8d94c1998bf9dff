/* rbs/version.h — the tool version, recorded in results.json, reports and the cache key. */
#ifndef RBS_VERSION_H
#define RBS_VERSION_H
#define RBS_VERSION "0.1.0"
#endif
