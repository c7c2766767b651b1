# frames_from_elf.awk - worst stack of some functions of a linked ARM image,
# from `arm-none-eabi-objdump -d`: a function's frame is what its push,
# vpush, sub sp and pre-indexed sp stores reserve; its callees are its bl /
# blx targets and tail branches to other functions. Prints "NAME BYTES" for
# each name in the variable `want` (space separated); "NAME ?" when it
# cannot bound one (recursion or missing).
function regs(list,    n, i, k, parts, r, a, b, size) {
    gsub(/[{}]/, "", list)
    n = split(list, parts, ",")
    size = 0
    for (i = 1; i <= n; i++) {
        r = parts[i]
        gsub(/ /, "", r)
        k = (r ~ /^d/) ? 8 : 4
        if (split(r, a, "-") == 2) {
            sub(/^[a-z]+/, "", a[1]); sub(/^[a-z]+/, "", a[2])
            size += k * (a[2] - a[1] + 1)
        } else {
            size += k
        }
    }
    return size
}
function worst(f,    best, i, c, w) {
    if (f in memo) return memo[f]
    if (!(f in frame)) return -1
    if (f in onpath) return -1
    onpath[f] = 1
    best = 0
    for (i = 1; i <= ncall[f]; i++) {
        c = callee[f, i]
        w = worst(c)
        if (w < 0) { delete onpath[f]; return -1 }
        if (w > best) best = w
    }
    delete onpath[f]
    memo[f] = frame[f] + best
    return memo[f]
}
BEGIN { FS = "\t" }
/^[0-9a-f]+ <[^>]+>:$/ {
    cur = $0
    sub(/^[0-9a-f]+ </, "", cur)
    sub(/>:$/, "", cur)
    frame[cur] = 0
    ncall[cur] = 0
    next
}
cur != "" && NF >= 3 {
    op = $3
    args = $4
    if (op ~ /^(push|stmdb)/ && (op ~ /^push/ || args ~ /^sp!/)) frame[cur] += regs(args)
    else if (op ~ /^vpush/) frame[cur] += regs(args)
    else if (op ~ /^sub/ && args ~ /^sp, (sp, )?#[0-9]+/) {
        v = args; sub(/^sp, (sp, )?#/, "", v); sub(/[^0-9].*$/, "", v); frame[cur] += v + 0
    } else if (args ~ /\[sp, #-[0-9]+\]!/) {
        v = args; sub(/.*\[sp, #-/, "", v); sub(/\].*$/, "", v); frame[cur] += v + 0
    }
    if (op ~ /^(bl|blx|b|b\.w|b\.n)$/ && args ~ /<[^>+]+>$/) {
        t = args; sub(/.*</, "", t); sub(/>$/, "", t)
        if (t != cur) { ncall[cur]++; callee[cur, ncall[cur]] = t }
    }
}
END {
    n = split(want, names, " ")
    for (i = 1; i <= n; i++) {
        w = worst(names[i])
        print names[i], (w < 0 ? "?" : w)
    }
}
