#pragma once
#ifdef __cplusplus
extern "C" {
#endif
void alloc_counter_start(void);
void alloc_counter_stop(void);
long alloc_counter_allocs(void);
long alloc_counter_frees(void);
#ifdef __cplusplus
}
#endif
