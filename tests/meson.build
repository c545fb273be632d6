subdir('c')
subdir('python')
