/* Planted bug: a recursive walk of the board's device tree (a const table) that keeps each
 * node's path in a local buffer; the tree has a cycle - the LUT node lists its parent as a
 * child, a copy-paste slip - so the walk recurses for ever.  The stack (2 KiB at the top of the
 * RAM: [__stack_bottom, __stack_top)) is left after about 32 calls of walk(), 64 bytes each, into
 * the stack guard below it.  Expected: exit 4 with --fail-on-trap, "store access fault at pc ...
 * (walk+...) ... (a stack overflow: ... in the stack guard ...)"; without memory protection the
 * calls would go on over .bss and the tree's nodes in .data. */
#include "lensvp_test.h"

#define PATH_LEN 48 /* longer paths are cut here */

struct node {
  const char *name;
  const struct node *const *children; /* null-terminated; null: a leaf */
};

static const struct node lensvp;
static const struct node *const lut_children[] = {&lensvp, 0}; /* the bug: a leaf, not {0} */
static const struct node regs = {"regs@40000000", 0};
static const struct node lut = {"lut@40010000", lut_children};
static const struct node cache = {"cache@40020000", 0};
static const struct node *const lensvp_children[] = {&regs, &lut, &cache, 0};
static const struct node lensvp = {"lensvp", lensvp_children};
static const struct node uart = {"uart@10000000", 0};
static const struct node finisher = {"finisher@100000", 0};
static const struct node *const soc_children[] = {&uart, &finisher, &lensvp, 0};
static const struct node soc = {"soc", soc_children};

static unsigned deepest; /* the longest path seen, for the report */

/* Counts the nodes under n (n included); parent is n's parent's path. */
static unsigned walk(const struct node *n, const char *parent) {
  char path[PATH_LEN];
  unsigned len = 0;
  for (const char *s = parent; *s && len < PATH_LEN - 1; ++s) path[len++] = *s;
  if (len < PATH_LEN - 1) path[len++] = '/';
  for (const char *s = n->name; *s && len < PATH_LEN - 1; ++s) path[len++] = *s;
  path[len] = '\0';
  if (len > deepest) deepest = len;
  unsigned count = 1;
  for (const struct node *const *c = n->children; c && *c; ++c) count += walk(*c, path);
  return count;
}

int main(void) {
  const unsigned nodes = walk(&soc, "");
  printf("device tree: %u nodes, longest path %u\n", nodes, deepest);
  LENSVP_CHECK(nodes == 7u);
  return 0;
}
