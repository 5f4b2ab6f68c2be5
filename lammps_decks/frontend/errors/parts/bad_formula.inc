# an included file with a broken formula on line 3
variable ok equal 1
variable bad equal 2*(3+
print "${bad}"
